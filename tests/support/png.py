"""PNG files for the shell tests, with Python's standard library only (Debian's python3 has no
imaging module): read an 8-bit RGB or RGBA PNG (what shadelab writes, and chromium's
screenshots), write one, and cut a rectangle out of one.

Usage: png.py crop IN.png X Y WIDTH HEIGHT OUT.png   the rectangle whose top-left pixel is
                                                      (X, Y), rows top to bottom
       png.py count-above IN.png X Y WIDTH HEIGHT LEVEL
                                                      prints how many of its pixels have a
                                                      channel above LEVEL (0-255)
       png.py count-coloured IN.png X Y WIDTH HEIGHT  prints how many of its pixels are not
                                                      grey (R, G and B not all equal)
       png.py pixel IN.png X Y 1 1                    prints that pixel as R,G,B,A
"""
import struct
import sys
import zlib


def read_png(data):
    """(width, height, rows of (r, g, b[, a]) tuples) of an 8-bit, non-interlaced RGB or RGBA
    PNG: what shadelab writes and chromium's screenshots are."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    at, idat, header = 8, b"", None
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0, f"unsupported PNG {header}"
    channels = 3 if colour == 2 else 4
    raw, stride, rows, previous = zlib.decompress(idat), width * channels, [], bytes(width * channels)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            corner = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        previous = bytes(line)
        rows.append([tuple(line[x * channels:(x + 1) * channels]) for x in range(width)])
    return width, height, rows


def write_png(path, width, height, rows):
    """Rows of (r, g, b, a) tuples as an 8-bit RGBA PNG, unfiltered."""
    raw = b"".join(b"\x00" + bytes(c for pixel in row for c in pixel[:4]) for row in rows)

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

    with open(path, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height,
                                                                     8, 6, 0, 0, 0)) +
                  chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def cut(path, x, y, width, height):
    image_width, image_height, rows = read_png(open(path, "rb").read())
    if x < 0 or y < 0 or x + width > image_width or y + height > image_height:
        raise SystemExit(f"{path}: {width}x{height} at ({x}, {y}) is outside its "
                         f"{image_width}x{image_height}")
    return [[(p + (255,))[:4] for p in row[x:x + width]] for row in rows[y:y + height]]


if __name__ == "__main__":
    command, path, x, y, width, height = sys.argv[1], sys.argv[2], *map(int, sys.argv[3:7])
    rows = cut(path, x, y, width, height)
    if command == "crop":
        write_png(sys.argv[7], width, height, rows)
    elif command == "count-coloured":
        print(sum(1 for row in rows for p in row if not p[0] == p[1] == p[2]))
    elif command == "pixel":
        print(",".join(map(str, rows[0][0])))
    elif command == "count-above":
        level = int(sys.argv[7])
        print(sum(1 for row in rows for p in row if max(p[:3]) > level))
    else:
        raise SystemExit(f"png.py: no command {command}")
