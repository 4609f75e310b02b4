"""The one reader of zip archives (SSPs and FMUs) in Python; crates/cosim-native/src/archive.rs is
the Rust one, with the same rules and messages.

An archive is refused as a whole when any entry's name leaves the directory it is extracted to
(absolute, a drive letter, a backslash, or a `..` part), is a link or another special file, is
encrypted, appears twice, or declares more than ENTRY_LIMIT bytes, or when all entries declare
more than TOTAL_LIMIT. Entries are streamed to disk with the count of bytes checked as they
inflate, so neither memory nor disk grows beyond the limits whatever the headers claim."""

import io
import os
import shutil
import stat
import tempfile
import zipfile
import zlib

from . import UserError

ENTRY_LIMIT = 256 * 1024 * 1024  # one inflated entry, bytes
TOTAL_LIMIT = 1024 * 1024 * 1024  # all entries of one archive, bytes
TEXT_LIMIT = 16 * 1024 * 1024  # an XML description read into memory, bytes
_CHUNK = 1 << 20


def entry_problem(info):
    """Why the entry `info` (a ZipInfo) may not be extracted, or None."""
    name = info.filename
    parts = name.split("/")
    if (not name or name.startswith("/") or "\\" in name or "\0" in name or (len(name) > 1 and name[1] == ":")
            or ".." in parts):
        return "leaves the archive (an absolute path, a drive, a backslash or '..')"
    kind = stat.S_IFMT(info.external_attr >> 16)
    if kind == stat.S_IFLNK:
        return "is a link (links are refused)"
    if kind not in (0, stat.S_IFREG, stat.S_IFDIR):
        return "is not a regular file or directory"
    if info.flag_bits & 0x1:
        return "is encrypted"
    return None


class Archive:
    """An opened and checked zip archive; `label` names it in every message."""

    def __init__(self, path, label=None):
        self.label = label or str(path)
        try:
            self.zip = zipfile.ZipFile(path)
        except OSError as e:
            raise UserError(f"{self.label}: {e.strerror or e}")
        except (zipfile.BadZipFile, ValueError) as e:
            raise UserError(f"{self.label}: not a zip archive ({e})")
        try:
            self._check()
        except Exception:
            self.zip.close()
            raise

    def _check(self):
        seen, total = set(), 0
        for info in self.zip.infolist():
            problem = entry_problem(info)
            if problem:
                raise UserError(f"{self.label}: entry '{info.filename}' {problem}")
            if info.filename in seen:
                raise UserError(f"{self.label}: entry '{info.filename}' appears twice")
            seen.add(info.filename)
            self._check_size(info.filename, info.file_size)
            total += info.file_size
            if total > TOTAL_LIMIT:
                raise UserError(f"{self.label}: the entries inflate to more than the limit of {TOTAL_LIMIT} bytes "
                                "for one archive")

    def _check_size(self, name, size, limit=ENTRY_LIMIT):
        if size > limit:
            raise UserError(f"{self.label}: entry '{name}' inflates to more than the limit of {limit} bytes")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.zip.close()

    def close(self):
        self.zip.close()

    def has(self, name):
        return name in self.zip.NameToInfo

    def _info(self, name):
        info = self.zip.NameToInfo.get(name)
        if info is None:
            raise KeyError(name)
        return info

    def stream(self, info, dst, limit):
        """Copies the entry into the open file `dst`, counting what it inflates to."""
        written = 0
        try:
            with self.zip.open(info) as src:
                while chunk := src.read(_CHUNK):
                    written += len(chunk)
                    self._check_size(info.filename, written, limit)
                    dst.write(chunk)
        except (zipfile.BadZipFile, zlib.error, EOFError, NotImplementedError, RuntimeError) as e:
            raise UserError(f"{self.label}: entry '{info.filename}' cannot be read ({e})")
        return written

    def read_text(self, name, limit=TEXT_LIMIT):
        """An entry's bytes, in memory: for descriptions, with their smaller limit."""
        info = self._info(name)
        self._check_size(name, info.file_size, limit)

        sink = io.BytesIO()
        self.stream(info, sink, limit)
        return sink.getvalue()

    def extract(self, name, target):
        """Writes the entry `name` to the new file `target`."""
        info = self._info(name)
        with open(target, "xb") as dst:
            self.stream(info, dst, ENTRY_LIMIT)

    def extract_all(self, directory):
        """Every entry under `directory` (an FMU for the masters that need its files)."""
        root = os.path.realpath(directory)
        for info in self.zip.infolist():
            target = os.path.join(root, *[p for p in info.filename.split("/") if p])
            if os.path.commonpath([root, os.path.realpath(target)]) != root:  # checked above; never trust one check
                raise UserError(f"{self.label}: entry '{info.filename}' leaves the archive")
            if info.is_dir():
                os.makedirs(target, exist_ok=True)
                continue
            os.makedirs(os.path.dirname(target), exist_ok=True)
            with open(target, "xb") as dst:
                self.stream(info, dst, ENTRY_LIMIT)


def extract_fmu(path, label=None):
    """Extracts the FMU at `path` into a new temporary directory and returns it; the caller
    removes it (on any error here it is removed already)."""
    directory = tempfile.mkdtemp(prefix="fmu-")
    try:
        with Archive(path, label) as a:
            a.extract_all(directory)
        return directory
    except BaseException:
        shutil.rmtree(directory, ignore_errors=True)
        raise


def model_description(path, label=None):
    """fmpy's ModelDescription of the FMU at `path`, read through the checks above."""
    from fmpy import read_model_description

    label = label or str(path)
    if not os.path.isfile(path):
        raise UserError(f"FMU not found: {path}")
    with Archive(path, label) as a, tempfile.TemporaryDirectory(prefix="fmu-md-") as d:
        try:
            text = a.read_text("modelDescription.xml")
        except KeyError:
            raise UserError(f"{label}: not an FMU (no modelDescription.xml)")
        with open(os.path.join(d, "modelDescription.xml"), "wb") as f:
            f.write(text)
        try:
            return read_model_description(d)
        except Exception as e:  # fmpy raises plain Exceptions for bad descriptions
            raise UserError(f"{label}: not a readable FMU ({e})")
