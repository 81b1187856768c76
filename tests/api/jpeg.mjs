// A whole baseline JPEG written from the format's layout (ITU T.81): one
// grey component of w x h pixels (multiples of 8), all mid-grey, so every
// 8x8 block is a DC difference of 0 (category 0) and an end of block, each
// a one-bit Huffman code '0'. SOI, DQT (all ones), SOF0, two DHTs, SOS,
// the packed codes padded with ones, EOI.
const segment = (marker, body) => {
  const head = Buffer.from([0xff, marker, 0, 0]);
  head.writeUInt16BE(body.length + 2, 2);
  return Buffer.concat([head, Buffer.from(body)]);
};

/** The JPEG's bytes; the offset of its SOF0 segment is at .sof. */
export function encodeGreyJpeg(w, h) {
  const blocks = (w / 8) * (h / 8);
  const data = Buffer.alloc(Math.ceil((2 * blocks) / 8), 0);
  const bits = 2 * blocks;
  if (bits % 8) data[data.length - 1] |= (1 << (8 - (bits % 8))) - 1;
  const sof = segment(0xc0, [8, h >> 8, h & 255, w >> 8, w & 255, 1, 1, 0x11, 0]);
  const parts = [
    Buffer.from([0xff, 0xd8]),
    segment(0xdb, [0, ...new Array(64).fill(1)]),
    sof,
    segment(0xc4, [0x00, 1, ...new Array(15).fill(0), 0]),
    segment(0xc4, [0x10, 1, ...new Array(15).fill(0), 0]),
    segment(0xda, [1, 1, 0x00, 0, 63, 0]),
    data,
    Buffer.from([0xff, 0xd9]),
  ];
  const out = Buffer.concat(parts);
  out.sof = 2 + parts[1].length;
  return out;
}
