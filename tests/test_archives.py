"""armature.archives: every zip the kit reads (FCStd, 3MF) read in bounded memory, each bound refused in one line.

The hostile archives are made here byte by byte (a zip's local headers, central
directory and end record), so that a member can declare what it likes: a
Document.xml of 1 GiB that a megabyte of deflate inflates to, or one that
declares a kilobyte and inflates to the same gigabyte.
"""

import json
import re
import struct
import subprocess
import sys
import zipfile
import zlib

import pytest

from armature import archives
from armature.freecad import pose_sheet
from armature.hierarchy import poses
from armature.meshes import canonical, mesh

from conftest import ARMATURE, ROOT

GIB = 2**30
PEAK_MB = 200
"""The most resident memory ``armature poses --from`` may take on a zip bomb (82 MB measured: its imports)."""


def deflated_zeros(size: int) -> bytes:
    """A raw deflate stream that inflates to ``size`` zero bytes (a whole number of MiB), about size / 1000
    bytes long: one MiB compressed once, its block repeated (each ends in a full flush, so they are equal)."""
    co = zlib.compressobj(9, zlib.DEFLATED, -15)
    block = co.compress(bytes(1 << 20)) + co.flush(zlib.Z_FULL_FLUSH)
    return block * (size >> 20) + b"\x03\x00"  # the final empty block


def write_zip(path, members, zip64_entries=None):
    """A zip of ``members``: (name, stored bytes, declared size, method, the CRC's bytes or None) each
    (``None``: a CRC of 0, which a bomb never reaches or does not match); with ``zip64_entries``, its end
    record says 0xFFFF and a zip64 end record before it says that many members (as a zip of more than
    65535 says)."""
    body, directory = b"", b""
    for name, data, declared, method, plain in members:
        raw = name.encode()
        crc = 0 if plain is None else zlib.crc32(plain)
        head = struct.pack("<IHHHHHIIIHH", 0x04034B50, 20, 0, method, 0, 0x21, crc, len(data), declared, len(raw), 0)
        directory += struct.pack(
            "<IHHHHHHIIIHHHHHII", 0x02014B50, 20, 20, 0, method, 0, 0x21, crc, len(data), declared, len(raw), 0, 0, 0,
            0, 0, len(body),
        ) + raw  # fmt: skip
        body += head + raw + data
    n, size, at = len(members), len(directory), len(body)
    zip64 = b""
    if zip64_entries is not None:
        e = zip64_entries
        zip64 = struct.pack("<IQHHIIQQQQ", 0x06064B50, 44, 45, 45, 0, 0, e, e, size, at)
        zip64 += struct.pack("<IIQI", 0x07064B50, 0, at + size, 1)
        n, size = 0xFFFF, 0xFFFFFFFF
    end = struct.pack("<IHHHHIIH", 0x06054B50, 0, 0, n, n, size, at, 0)
    path.write_bytes(body + directory + zip64 + end)
    return path


def deflated(plain: bytes) -> bytes:
    return zlib.compress(plain)[2:-4]  # the raw deflate stream, without zlib's header and checksum


_LIMITED = """
import json, os, resource, subprocess, sys
limit = int(sys.argv[1])
proc = subprocess.Popen(sys.argv[2:], preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_AS, (limit, limit)))
_, status, usage = os.wait4(proc.pid, 0)
print(json.dumps([os.waitstatus_to_exitcode(status), usage.ru_maxrss]), file=sys.stderr)
"""
"""Runs a command under an address-space limit and prints its exit code and its peak resident KB last on
stderr. A process of its own, small: a child forked from the suite's worker starts with the worker's
resident peak (Linux carries an exec'ing process's old peak into ``ru_maxrss``), so the worker itself cannot
fork the child it measures."""


def run_limited(args, limit=GIB):
    """Run ``armature ARGS`` under an address-space limit; returns (exit code, stderr, peak resident MB)."""
    proc = subprocess.run(
        [sys.executable, "-c", _LIMITED, str(limit), *ARMATURE, *args],
        cwd=ROOT, stdin=subprocess.DEVNULL, capture_output=True, text=True, check=False,
    )  # fmt: skip
    err, _, last = proc.stderr.rstrip("\n").rpartition("\n")
    code, peak_kb = json.loads(last)
    return code, err, peak_kb / 1024


BOMBS = {
    "declared": (GIB, "Document.xml would inflate to 1073741824 bytes, past the kit's bound of 256 MiB"),
    "lying": (1000, "Document.xml is damaged"),  # it declares 1000 bytes and inflates to 1 GiB
}


@pytest.mark.parametrize("kind", BOMBS)
def test_a_1_gib_zip_bomb_is_refused_in_one_line_exit_2_in_bounded_memory(tmp_path, kind):
    declared, words = BOMBS[kind]
    bomb = write_zip(tmp_path / "bomb.FCStd", [("Document.xml", deflated_zeros(GIB), declared, 8, None)])
    target = tmp_path / "robot_arm.json"
    original = (ROOT / "poses" / "robot_arm.json").read_text()
    target.write_text(original)
    code, err, peak = run_limited(["poses", "robot_arm", "--from", str(bomb), "--write", "--poses", str(target)])
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert str(bomb) in lines[0] and words in lines[0], lines[0]
    assert peak < PEAK_MB, f"peak resident memory {peak:.0f} MB"
    assert target.read_text() == original
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bomb.FCStd", "robot_arm.json"]


def test_the_bomb_is_a_real_one(tmp_path):
    """The bomb's deflate inflates to what it says (its first MiB read through zipfile's own stream)."""
    bomb = write_zip(tmp_path / "bomb.zip", [("Document.xml", deflated_zeros(4 << 20), 4 << 20, 8, None)])
    with zipfile.ZipFile(bomb) as z, z.open("Document.xml") as f:
        assert f.read(1 << 20) == bytes(1 << 20)
    assert len(deflated_zeros(GIB)) < 1.1e6


def test_a_zip_of_too_many_members_is_refused_before_its_directory_is_read(tmp_path):
    """Counted from the end record: a zip Python's zipfile wrote, one member past the bound."""
    path = tmp_path / "many.zip"
    count = archives.ENTRY_LIMIT + 1
    with zipfile.ZipFile(path, "w") as z:
        for i in range(count):
            z.writestr(f"{i}", b"")
    with pytest.raises(archives.ArchiveRefused, match=re.escape(f"many.zip: holds {count} members, past the kit's")):
        archives.check(path)


def test_past_65535_members_the_count_is_the_zip64_end_record_s(tmp_path):
    path = write_zip(tmp_path / "wide.zip", [("a", b"", 0, 0, b"")], zip64_entries=1)
    assert [i.filename for i in archives.check(path)] == ["a"]  # zipfile reads the zip64 record too
    path = write_zip(tmp_path / "many.zip", [("a", b"", 0, 0, b"")], zip64_entries=70000)
    with pytest.raises(archives.ArchiveRefused, match=re.escape("many.zip: holds 70000 members, past the kit's")):
        archives.check(path)


def test_a_central_directory_past_its_bound_is_refused(tmp_path, monkeypatch):
    path = write_zip(tmp_path / "wide.zip", [(f"{'x' * 200}{i}", b"", 0, 0, b"") for i in range(3)])
    assert archives.check(path)
    monkeypatch.setattr(archives, "DIRECTORY_LIMIT", 500)
    with pytest.raises(
        archives.ArchiveRefused,
        match=re.escape("wide.zip: has a central directory of 741 bytes, past the kit's bound of"),
    ):
        archives.check(path)


def test_members_together_past_the_total_are_refused(tmp_path):
    data = deflated(bytes(1000))
    path = write_zip(tmp_path / "pair.zip", [("a", data, 1000, 8, bytes(1000)), ("b", data, 1000, 8, bytes(1000))])
    assert archives.read_all(path) == {"a": bytes(1000), "b": bytes(1000)}
    with pytest.raises(
        archives.ArchiveRefused, match=re.escape("would inflate to 2000 bytes together, past the kit's bound")
    ):
        archives.read_all(path, total=1999)


@pytest.mark.parametrize(
    "content, words",
    [
        (b"not a zip at all", "junk.FCStd: is not a zip archive (it has no end of central directory)"),
        (b"PK\x05\x06" + bytes(18), "junk.FCStd: has no member Document.xml"),
    ],
)
def test_what_is_no_zip_or_lacks_the_member_is_refused_in_one_line(tmp_path, content, words):
    path = tmp_path / "junk.FCStd"
    path.write_bytes(content)
    with pytest.raises(archives.ArchiveRefused) as caught:
        pose_sheet.cells(path)
    assert str(caught.value) == f"{tmp_path}/{words}"


def _document(tmp_path, xml: bytes):
    return write_zip(tmp_path / "doc.FCStd", [("Document.xml", deflated(xml), len(xml), 8, xml)])


def _sheet(cells: int, extra: bytes = b"") -> bytes:
    rows = b"".join(b'<Cell address="A%d" content="x"/>' % (i + 1) for i in range(cells))
    return (
        b"<?xml version='1.0' encoding='utf-8'?>\n" + extra + b'<Document><ObjectData><Object name="Pose"><Properties>'
        b'<Property name="Label"><String value="Pose"/></Property>'
        b'<Property name="cells"><Cells>' + rows + b"</Cells></Property></Properties></Object></ObjectData></Document>"
    )


def test_a_sheet_is_read_up_to_its_bound_of_cells(tmp_path):
    assert len(pose_sheet.cells(_document(tmp_path, _sheet(10)))) == 10
    with pytest.raises(
        poses.PoseError, match=re.escape(f"doc.FCStd: a spreadsheet of it holds more than {pose_sheet.CELL_LIMIT}")
    ):
        pose_sheet.cells(_document(tmp_path, _sheet(pose_sheet.CELL_LIMIT + 1)))


def test_a_tag_past_its_bound_is_refused_before_the_parser_holds_it(tmp_path):
    long = b'<Object name="' + b"x" * (pose_sheet.TOKEN_LIMIT + 1) + b'"/>'
    with pytest.raises(
        poses.PoseError, match=r"doc\.FCStd: its Document\.xml runs 4194\d+ bytes without closing a tag"
    ):
        pose_sheet.cells(_document(tmp_path, _sheet(1).replace(b"<ObjectData>", b"<ObjectData>" + long)))


def test_a_doctype_is_refused_no_entity_is_expanded(tmp_path):
    laughs = b'<!DOCTYPE d [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]>\n'
    with pytest.raises(poses.PoseError, match=re.escape("doc.FCStd: its Document.xml declares a DOCTYPE")):
        pose_sheet.cells(_document(tmp_path, _sheet(1, laughs)))


def test_a_3mf_past_the_bound_is_refused_before_it_is_inflated(tmp_path):
    """The kit's own 3MF reads (its canonical rewrite, a mesh read through trimesh) check the same bounds."""
    bomb = write_zip(tmp_path / "bomb.3mf", [("3D/3dmodel.model", deflated_zeros(GIB), GIB, 8, None)])
    for read in (canonical.rewrite, mesh.read):
        with pytest.raises(
            archives.ArchiveRefused, match=re.escape("bomb.3mf: 3D/3dmodel.model would inflate to 1073741824")
        ):
            read(bomb)


def test_a_member_read_is_never_more_than_its_declared_size(tmp_path):
    """A stored member that holds more bytes than it declares yields the declared ones, or is refused by its CRC."""
    path = write_zip(tmp_path / "stored.zip", [("m", b"abcdef", 3, 0, b"abcdef")])
    with pytest.raises(archives.ArchiveRefused, match=re.escape("stored.zip: m is damaged")):
        archives.read(path, "m")
    assert archives.read(write_zip(tmp_path / "ok.zip", [("m", b"abcdef", 3, 0, b"abc")]), "m") == b"abc"
