// Twin of the numpy functions the course's views use, with numpy's own rounding, so a grid
// made here holds the same numbers as the one Python makes.

import { pow10 } from "./libm.js";

/**
 * numpy.linspace(start, stop, num) with its rounding: i * step + start, the last set to stop.
 * @param {number} start
 * @param {number} stop
 * @param {number} num number of points (>= 0).
 * @param {Float64Array} [into] an array of length num to fill instead of a new one.
 * @returns {Float64Array} length num.
 */
export function linspace(start, stop, num, into) {
  const y = into || new Float64Array(num);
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

/**
 * numpy.geomspace(start, stop, num) for 0 < start, stop: 10 ** linspace(log10(start),
 * log10(stop), num), each power correctly rounded as numpy's (glibc's pow), the ends set to
 * start and stop.
 * @param {number} start > 0
 * @param {number} stop > 0
 * @param {number} num number of points (>= 0)
 * @returns {Float64Array} length num
 */
export function geomspace(start, stop, num) {
  const y = linspace(Math.log10(start), Math.log10(stop), num);
  for (let i = 0; i < num; i++) y[i] = pow10(y[i]);
  if (num > 0) y[0] = start;
  if (num > 1) y[num - 1] = stop;
  return y;
}

/**
 * numpy.unique of a flat array of finite numbers: sorted ascending, each value once.
 * @param {ArrayLike<number>} values
 * @returns {Float64Array}
 */
export function unique(values) {
  const sorted = Float64Array.from(values).sort();
  let n = 0;
  for (let i = 0; i < sorted.length; i++) {
    if (i === 0 || sorted[i] !== sorted[n - 1]) sorted[n++] = sorted[i];
  }
  return sorted.slice(0, n);
}

const SPACING_F64 = new Float64Array(1);
const SPACING_BITS = new BigInt64Array(SPACING_F64.buffer);

/**
 * numpy.spacing(x) for a finite x: the distance from x to the next double away from zero.
 * @param {number} x
 * @returns {number} negative for x < 0, else positive (numpy.spacing(-0.0) is positive too).
 */
export function spacing(x) {
  const a = Math.abs(x);
  SPACING_F64[0] = a;
  SPACING_BITS[0] += 1n;
  const gap = SPACING_F64[0] - a;
  return x < 0 ? -gap : gap;
}
