#!/usr/bin/env python3
"""Writes a corpus of .npy files and NumPy's verdict on each, for the differential test of
frdp's .npy reader (tests/test_io.cpp): hand-written headers around every rule of
numpy.lib.format, plus seeded mutations of valid files.

    npy_corpus.py OUTDIR [SEED] [COUNT]

OUTDIR/verdicts.txt has one line per file: `NAME accept SHAPE... ; VALUES...` with the
array as NumPy reads it (as float64), or `NAME reject`.
"""
import io
import os
import random
import struct
import sys

import numpy as np

out = sys.argv[1]
seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
count = int(sys.argv[3]) if len(sys.argv) > 3 else 400
os.makedirs(out, exist_ok=True)


def framed(header, data, version=1):
    h = header.encode("latin1")
    if version == 1:
        return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(h)) + h + data
    return b"\x93NUMPY" + bytes([version, 0]) + struct.pack("<I", len(h)) + h + data


def dict_header(descr="'<f8'", order="False", shape="(2, 3)", extra=""):
    return "{'descr': %s, 'fortran_order': %s, 'shape': %s, %s}" % (descr, order, shape, extra)


data6 = np.arange(6, dtype="<f8").tobytes()
cases = {
    "valid": framed(dict_header() + "\n", data6),
    "valid_v2": framed(dict_header() + "\n", data6, 2),
    "valid_v3": framed(dict_header() + "\n", data6, 3),
    "valid_dq": framed('{"descr": "<f8", "fortran_order": False, "shape": (2, 3)}', data6),
    "valid_scalar": framed(dict_header(shape="()"), data6[:8]),
    "valid_empty": framed(dict_header(shape="(0,)"), b""),
    "valid_i1": framed(dict_header(descr="'|i1'", shape="(3,)"), b"\x01\xff\x02"),
    "valid_b1": framed(dict_header(descr="'|b1'", shape="(2,)"), b"\x01\x00"),
    "valid_f4": framed(dict_header(descr="'<f4'", shape="(2,)"), np.array([1.5, -2], "<f4").tobytes()),
    "valid_nodescr_order": framed(dict_header(descr="'f8'"), data6),
    "valid_trailing_data": framed(dict_header(), data6 + b"extra"),
    "valid_spaces": framed("{ 'descr' :'<f8' ,'fortran_order':False,'shape':( 2 ,3 ,) }   \n", data6),
    "bad_magic": b"\x93NUMPX\x01\x00" + framed(dict_header(), data6)[8:],
    "bad_version": framed(dict_header(), data6, 4),
    "negative_dim": framed(dict_header(shape="(-2, 3)"), data6),
    "int_not_tuple": framed(dict_header(shape="(6)"), data6),
    "list_shape": framed(dict_header(shape="[2, 3]"), data6),
    "extra_key": framed(dict_header(extra="'x': 1"), data6),
    "missing_shape": framed("{'descr': '<f8', 'fortran_order': False}", data6),
    "text_after": framed(dict_header() + " x", data6),
    "order_int": framed(dict_header(order="1"), data6),
    "order_true": framed(dict_header(order="True"), data6),
    "leading_zero": framed(dict_header(shape="(02, 3)"), data6),
    "bool_dim": framed(dict_header(shape="(True, 3)"), data6),
    "nested_shape": framed(dict_header(shape="((2,), 3)"), data6),
    "descr_space": framed(dict_header(descr="'<f8 '"), data6),
    "bytes_key": framed("{b'descr': '<f8', 'fortran_order': False, 'shape': (2, 3)}", data6),
    "truncated_data": framed(dict_header(shape="(100,)"), data6),
    "huge_dim": framed(dict_header(shape="(1000000000000,)"), data6),
    "claims_1e8": framed(dict_header(shape="(100000000,)"), data6),
    "dim_40_digits": framed(dict_header(shape="(" + "9" * 40 + ",)"), data6),
    "overflow_product": framed(dict_header(shape="(4, 4611686018427387904)"), data6),
    "big_endian": framed(dict_header(descr="'>f8'"), data6),
    "header_len_past_end": b"\x93NUMPY\x01\x00" + struct.pack("<H", 5000) + b"{'descr'",
    "header_too_long": framed(dict_header() + " " * 10001 + "\n", data6),
    "not_a_dict": framed("('<f8', False, (2, 3))", data6),
    "empty_header": framed("", data6),
}
valid = framed(dict_header(shape="(2, 3)", extra="") + " " * 6 + "\n", data6)
rng = random.Random(seed)
alphabet = b"{}()[],:'\" 0123456789-+TrueFalsLx\n\\"
for k in range(count):
    b = bytearray(valid)
    for _ in range(rng.randint(1, 3)):
        pos = rng.randrange(10, len(b) - len(data6))
        op = rng.randrange(3)
        if op == 0:
            b[pos] = rng.choice(alphabet)
        elif op == 1:
            b.insert(pos, rng.choice(alphabet))
        else:
            del b[pos]
    cases["mutant_%03d" % k] = bytes(b)

with open(os.path.join(out, "verdicts.txt"), "w") as v:
    for name, blob in cases.items():
        with open(os.path.join(out, name + ".npy"), "wb") as f:
            f.write(blob)
        try:
            a = np.load(io.BytesIO(blob), allow_pickle=False)
            flat = np.asarray(a, dtype=np.float64).ravel()
            v.write("%s accept %s ; %s\n" % (name, " ".join(map(str, a.shape)),
                                             " ".join(repr(float(x)) for x in flat)))
        except Exception:
            v.write("%s reject\n" % name)
