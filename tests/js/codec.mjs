// The JSON codec of the test runners (the same as tests/js/jsrun.py): {"$float": "nan" | "inf" |
// "-inf" | "-0"} for the numbers JSON cannot carry, {"$f64": base64} for a Float64Array
// (little-endian bytes). `decode` is JSON.parse's reviver, `encode` JSON.stringify's replacer.

export function decode(key, value) {
  if (value !== null && typeof value === "object" && !Array.isArray(value)) {
    if ("$float" in value) return { nan: NaN, inf: Infinity, "-inf": -Infinity, "-0": -0 }[value.$float];
    if ("$f64" in value) {
      const bytes = Buffer.from(value.$f64, "base64");
      return new Float64Array(new Uint8Array(bytes).buffer);
    }
  }
  return value;
}

export function encode(key, value) {
  if (value instanceof Float64Array) {
    return { $f64: Buffer.from(value.buffer, value.byteOffset, value.byteLength).toString("base64") };
  }
  if (typeof value === "number") {
    if (Number.isNaN(value)) return { $float: "nan" };
    if (value === Infinity) return { $float: "inf" };
    if (value === -Infinity) return { $float: "-inf" };
    if (Object.is(value, -0)) return { $float: "-0" };
  }
  return value;
}
