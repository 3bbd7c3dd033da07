// TF colours are linear light (the renderer composites in linear); swatches and pickers are sRGB.

export function linearToSrgb(v) {
  v = Math.min(1, Math.max(0, v));
  return v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055;
}

export function srgbToLinear(v) {
  v = Math.min(1, Math.max(0, v));
  return v <= 0.04045 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4);
}

export function linearToHex(r, g, b) {
  const h = (v) => Math.round(linearToSrgb(v) * 255).toString(16).padStart(2, '0');
  return `#${h(r)}${h(g)}${h(b)}`;
}

export function hexToLinear(hex) {
  const n = parseInt(hex.slice(1), 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255].map((c) => srgbToLinear(c / 255));
}

export function cssColour(r, g, b, alpha = 1) {
  const s = (v) => Math.round(linearToSrgb(v) * 255);
  return `rgba(${s(r)}, ${s(g)}, ${s(b)}, ${alpha})`;
}
