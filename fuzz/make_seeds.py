#!/usr/bin/env python3
"""Writes the small seed corpus of the fuzz targets (fuzz/corpus/<format>/): valid files of each
format, a few hundred bytes each, covering the encodings and header fields the readers handle.
Run from anywhere; the files are committed, so this is only needed to change the seeds."""
import base64
import gzip
import io
import os
import struct
import zipfile
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def write(fmt, name, data):
    d = os.path.join(HERE, "corpus", fmt)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def gz(b):
    return gzip.compress(b, mtime=0)


vox8 = bytes(range(24))  # 4 x 3 x 2 uint8
vox16 = struct.pack("<24h", *[i * 37 - 400 for i in range(24)])

# NRRD
base = "NRRD0004\ndimension: 3\nsizes: 4 3 2\n"
write("nrrd", "raw_u8.nrrd", (base + "type: uchar\nencoding: raw\nspacings: 1 2 3\n\n").encode() + vox8)
write("nrrd", "gzip_i16.nrrd", (base + "type: short\nendian: little\nencoding: gzip\n"
                                "space: left-posterior-superior\n"
                                "space directions: (0,1,0) (-2,0,0) (0,0,3)\n"
                                "space origin: (1,2,3)\nkinds: domain domain domain\n\n").encode() + gz(vox16))
write("nrrd", "ascii_f.nrrd", base + "type: float\nencoding: ascii\nspace: RAS\n"
      "space directions: (1,0,0) (0,1,0) (0,0,1)\n\n" + " ".join(str(i * 0.5) for i in range(24)) + "\n")
write("nrrd", "hex_be.nrrd", base + "type: ushort\nendian: big\nencoding: hex\nline skip: 0\n"
      "byte skip: 0\n\n" + struct.pack(">24H", *range(24)).hex() + "\n")
write("nrrd", "vector4d.nrrd", ("NRRD0005\ndimension: 4\nsizes: 1 4 3 2\ntype: uint8\nencoding: raw\n"
                                "kinds: scalar domain domain domain\nspace: 3D-left-handed\n"
                                "space directions: none (1,0,0) (0,1,0) (0,0,1)\nkey:=value\n\n").encode() + vox8)

# MetaImage (attached .mha)
mha = "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\n"
write("metaimage", "raw.mha", (mha + "ElementType = MET_UCHAR\nElementSpacing = 1 1 2\n"
                               "Offset = 0 0 0\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\n"
                               "ElementDataFile = LOCAL\n").encode() + vox8)
write("metaimage", "zlib.mha", (mha + "ElementType = MET_SHORT\nBinaryData = True\n"
                                "BinaryDataByteOrderMSB = False\nCompressedData = True\n"
                                "CompressedDataSize = 3\nElementDataFile = LOCAL\n").encode() + zlib.compress(vox16))
write("metaimage", "ascii.mha", mha + "ElementType = MET_DOUBLE\nBinaryData = False\n"
      "ElementDataFile = LOCAL\n" + " ".join(str(i) for i in range(24)) + "\n")

# VTK legacy
head = "# vtk DataFile Version 3.0\nseed\n"
sp = "DATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 24\n"
write("vtk", "binary.vtk", (head + "BINARY\n" + sp + "VECTORS v unsigned_char\n").encode() + bytes(72) +
      b"\nSCALARS s short 1\nLOOKUP_TABLE default\n" + struct.pack(">24h", *range(24)) + b"\n")
write("vtk", "ascii.vtk", head + "ASCII\n" + sp.replace("POINT_DATA", "CELL_DATA 6\nSCALARS c float\n"
      "LOOKUP_TABLE default\n1 2 3 4 5 6\nPOINT_DATA") + "FIELD f 1\na 1 24 int\n" +
      " ".join(["1"] * 24) + "\nSCALARS s float\nLOOKUP_TABLE default\n" + " ".join(["2.5"] * 24) + "\n")


# VTI
def vti(attrs, array, appended=None, enc="raw"):
    s = ('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" %s>\n'
         '<ImageData WholeExtent="0 3 0 2 0 1" Origin="0 0 0" Spacing="1 1 1" Direction="1 0 0 0 1 0 0 0 1">\n'
         '<Piece Extent="0 3 0 2 0 1">\n<PointData Scalars="s">\n%s\n</PointData>\n</Piece>\n</ImageData>\n') % (attrs, array)
    s = s.encode()
    if appended is not None:
        s += ('<AppendedData encoding="%s">\n_' % enc).encode() + appended + b"\n</AppendedData>\n"
    return s + b"</VTKFile>\n"


def vtk_blocks(raw, block, wide=False):
    blocks = [zlib.compress(raw[i:i + block]) for i in range(0, len(raw), block)]
    fmt = "<Q" if wide else "<I"
    h = struct.pack(fmt, len(blocks)) + struct.pack(fmt, block) + struct.pack(fmt, len(raw) % block)
    for b in blocks:
        h += struct.pack(fmt, len(b))
    return h + b"".join(blocks)


arr = '<DataArray type="UInt8" Name="s" NumberOfComponents="1" format="%s"%s>%s</DataArray>'
write("vti", "ascii.vti", vti("", arr % ("ascii", "", " ".join(str(b) for b in vox8))))
write("vti", "base64.vti", vti("", arr % ("binary", "", (base64.b64encode(struct.pack("<I", 24)) +
                                                         base64.b64encode(vox8)).decode())))
write("vti", "zlib64.vti", vti('header_type="UInt64" compressor="vtkZLibDataCompressor"',
                               arr % ("binary", "", base64.b64encode(vtk_blocks(vox8, 10, True)).decode())))
write("vti", "appended.vti", vti('compressor="vtkZLibDataCompressor"', arr % ("appended", ' offset="0"', ""),
                                 vtk_blocks(vox8, 16)))
write("vti", "appended64.vti", vti("", arr % ("appended", ' offset="0"', ""),
                                   base64.b64encode(struct.pack("<I", 24) + vox8), "base64"))

# SLC: 4x3 slices, two of them run-length encoded
rle = bytes([0x83, 1, 2, 3, 0x09, 7, 0])
slc = b"11111\n4 3 2 8\n1.0 1.0 2.0\n1 6 0 1\n2 2 X" + bytes(12)
slc += b"%d X" % len(rle) + rle + b"\n3 X" + bytes([0x0c, 5, 0])
write("slc", "rle.slc", slc)
write("slc", "raw.slc", b"11111\n4 3 1 8\n1 1 1\n1 6 0 0\n1 1 X\x00\x00\x00" + b"12 X" + bytes(range(12)))

# MGH / MGZ: big-endian header of 284 bytes
def mgh(w, h, d, t, data):
    hdr = struct.pack(">7i", 1, w, h, d, 1, t, 0) + struct.pack(">h", 1)
    hdr += struct.pack(">3f", 1, 1, 1) + struct.pack(">9f", -1, 0, 0, 0, 0, -1, 0, 1, 0) + struct.pack(">3f", 0, 0, 0)
    return hdr + bytes(284 - len(hdr)) + data


write("mgh", "u8.mgh", mgh(4, 3, 2, 0, vox8))
write("mgh", "short.mgz", gz(mgh(4, 3, 2, 4, struct.pack(">24h", *range(24)))))
write("mgh", "float.mgh", mgh(2, 2, 1, 3, struct.pack(">4f", 0.5, 1.5, 2.5, 3.5)))

# vtk.js index.json (the data file is external: the fuzz target reads no other file)
write("vtkjs", "index.json", '{"vtkClass": "vtkImageData", "spacing": [1, 1, 2], "origin": [0, 0, 0], '
      '"extent": [0, 3, 0, 2, 0, 1], "direction": [1, 0, 0, 0, 1, 0, 0, 0, 1], "pointData": {"arrays": ['
      '{"data": {"numberOfComponents": 1, "name": "s", "dataType": "Uint8Array", "size": 24, '
      '"ref": {"registration": "setScalars", "encode": "LittleEndian", "basepath": "data", "id": "abc"}}}]}}')


# NIfTI-1 (single file, little- and big-endian) and NIfTI-2
def nifti1(endian, dt, bitpix, data, slope=0.0, sform=True):
    h = bytearray(352)
    struct.pack_into(endian + "i", h, 0, 348)
    struct.pack_into(endian + "8h", h, 40, 3, 4, 3, 2, 1, 1, 1, 1)
    struct.pack_into(endian + "hh", h, 70, dt, bitpix)
    struct.pack_into(endian + "8f", h, 76, 1, 1, 2, 3, 1, 1, 1, 1)
    struct.pack_into(endian + "3f", h, 108, 352, slope, 0)
    struct.pack_into(endian + "hh", h, 252, 1, 1 if sform else 0)
    struct.pack_into(endian + "3f", h, 256, 0, 0, 1)  # quatern_b..d: a 180 degree turn
    struct.pack_into(endian + "12f", h, 280, -1, 0, 0, 10, 0, 2, 0, 20, 0, 0, 3, 30)
    h[344:348] = b"n+1\0"
    return bytes(h) + data


write("nifti", "u8.nii", nifti1("<", 2, 8, vox8))
write("nifti", "be_i16_slope.nii", nifti1(">", 4, 16, struct.pack(">24h", *range(24)), slope=0.5, sform=False))
write("nifti", "gz.nii.gz", gz(nifti1("<", 16, 32, struct.pack("<24f", *range(24)))))
n2 = bytearray(544)
struct.pack_into("<i", n2, 0, 540)
n2[4:12] = b"n+2\0\r\n\x1a\n"
struct.pack_into("<hh", n2, 12, 2, 8)
struct.pack_into("<8q", n2, 16, 3, 4, 3, 2, 1, 1, 1, 1)
struct.pack_into("<8d", n2, 104, 1, 1, 1, 1, 1, 1, 1, 1)
struct.pack_into("<q", n2, 168, 544)
struct.pack_into("<i", n2, 348, 1)
struct.pack_into("<12d", n2, 400, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0)
write("nifti", "n2.nii", bytes(n2) + vox8)

# zip: a stored and a deflated member
buf = io.BytesIO()
with zipfile.ZipFile(buf, "w") as z:
    z.writestr(zipfile.ZipInfo("dir/"), b"")
    z.writestr("dir/a.bin", vox8, compress_type=zipfile.ZIP_STORED)
    z.writestr("dir/b.bin", vox16 * 4, compress_type=zipfile.ZIP_DEFLATED)
write("zip", "two.zip", buf.getvalue())
print("seeds written under", os.path.join(HERE, "corpus"))
