// Twin of the numpy functions the course's views use, with numpy's own rounding, so a grid
// made here holds the same numbers as the one Python makes.

/**
 * numpy.linspace(start, stop, num) with its rounding: i * step + start, the last set to stop.
 * @param {number} start
 * @param {number} stop
 * @param {number} num number of points (>= 0).
 * @returns {Float64Array} length num.
 */
export function linspace(start, stop, num) {
  const y = new Float64Array(num);
  const div = num - 1;
  const delta = stop - start;
  if (div > 0) {
    const step = delta / div;
    if (step === 0) {
      for (let i = 0; i < num; i++) y[i] = (i / div) * delta;
    } else {
      for (let i = 0; i < num; i++) y[i] = i * step;
    }
  } else {
    for (let i = 0; i < num; i++) y[i] = i * delta;
  }
  for (let i = 0; i < num; i++) y[i] += start;
  if (num > 1) y[num - 1] = stop;
  return y;
}
