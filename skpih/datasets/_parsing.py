"""Strict CSV parsing for the trajectory directory readers.

Grammar of a number cell: a plain decimal number with an optional exponent,
``[+-]?(digits[.digits]|.digits)([eE][+-]?digits)?``, ASCII digits only,
optionally surrounded by spaces or tabs. Anything else (``1_5``, ``0x10``,
``nan``, ``inf``, ``1,5`` in quotes, an empty cell) is an error naming the
file, the line and the column, as is a number that overflows float64
(``1e400``). Files are UTF-8, with or without a byte order mark, and end with
a line end; blank lines are refused except at the end of the file.

Two readers implement the grammar and agree on every input (the tests check
it): :func:`read_number_table` first scans the raw bytes in blocks (constant
memory) and, when every data byte is one of ``0-9 + - . e E , space tab``,
no cell is quoted and the comma count matches the header, lets pandas'
C parser read every column straight into float64, the exact value of every
decimal (pandas' default from 3.1 on, ``float_precision="round_trip"``
before it). On any doubt, or to name
a problem, it falls back to :func:`strict_number_table`, Python's ``csv``
module with a regular expression per cell, which decides and produces the
error message.
"""

import csv
import io
import re
from array import array

import numpy as np
import pandas as pd

__all__ = ["NUMBER", "read_header", "read_text_table", "read_number_table",
           "strict_number_table"]

#: A number cell, as a regular expression (to be matched in full).
NUMBER = re.compile(r"[ \t]*[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?[ \t]*")
_NUMBER_BYTES = b"0123456789+-.eE, \t\r\n"
_BOM = b"\xef\xbb\xbf"
_BLOCK = 1 << 20
_ROWS_PER_BLOCK = 1 << 16
_NON_FINITE = ("nan", "inf", "infinity")
# pandas >= 3.1 parses decimals exactly by default and deprecates the option.
_EXACT_FLOATS = (
    {} if tuple(int(p) for p in pd.__version__.split(".")[:2]) >= (3, 1)
    else {"float_precision": "round_trip"}
)


def _decode_error(where):
    return ValueError(f"{where}: not a UTF-8 text (CSV) file.")


def _check_header(header, where):
    header = [name.strip() for name in header]
    seen = set()
    for name in header:
        if name in seen:
            raise ValueError(f"{where}: the header names column {name!r} twice.")
        seen.add(name)
    return header


def column_indices(header, wanted, where):
    """Positions of the ``wanted`` column names in ``header``."""
    missing = [name for name in wanted if name not in header]
    if missing:
        raise ValueError(
            f"{where}: missing column(s) {', '.join(map(repr, missing))}; the "
            f"header is {', '.join(map(repr, header))}."
        )
    return [header.index(name) for name in wanted]


def read_header(path, where):
    """The column names (stripped) of a CSV file's first line, or None if
    the file has none (the readers then name the problem)."""
    try:
        with open(path, newline="", encoding="utf-8-sig") as handle:
            first = handle.readline(1 << 20)
    except UnicodeDecodeError:
        raise _decode_error(where) from None
    try:
        row = next(csv.reader([first]), None)
    except csv.Error:
        return None
    return None if not row else [name.strip() for name in row]


def read_text_table(path, where):
    """Header (stripped names) and data rows of a small CSV file (a manifest).

    Raises a ``ValueError`` naming ``where`` for an empty or truncated file,
    a file that is not UTF-8, malformed CSV, a duplicate column name, an
    empty line (except at the end) or a line whose field count differs from
    the header's. A UTF-8 byte order mark is accepted.
    """
    try:
        with open(path, newline="", encoding="utf-8-sig") as handle:
            text = handle.read()
    except UnicodeDecodeError:
        raise _decode_error(where) from None
    if not text.strip():
        raise ValueError(f"{where}: the file is empty (no header, no data).")
    if not text.endswith(("\n", "\r")):
        raise ValueError(f"{where}: the last line has no line end (truncated file?).")
    try:
        lines = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise ValueError(f"{where}: malformed CSV ({exc}).") from None
    while lines and not lines[-1]:
        lines.pop()
    header = _check_header(lines[0], where)
    rows = lines[1:]
    for lineno, row in enumerate(rows, start=2):
        _check_fields(row, len(header), lineno, where)
    return header, rows


def _check_fields(row, n_fields, lineno, where):
    if not row:
        raise ValueError(f"{where}: line {lineno} is empty.")
    if len(row) != n_fields:
        raise ValueError(
            f"{where}: line {lineno} has {len(row)} fields but the header has "
            f"{n_fields} (truncated or malformed line)."
        )


def _cell_error(cell, lineno, name, where):
    word = cell.strip().lstrip("+-").lower()
    if word in _NON_FINITE:
        return ValueError(
            f"{where}: line {lineno}, column {name!r}: value {cell!r} is not "
            "finite (NaN and inf are not accepted)."
        )
    return ValueError(
        f"{where}: line {lineno}, column {name!r}: cannot parse {cell!r} as a "
        "number (only plain decimal numbers such as -1.25 or 3e-2 are accepted)."
    )


def strict_number_table(path, names, where, widths=None):
    """Read the columns ``names`` of a CSV file as float64, strictly.

    The reference implementation of the grammar (module docstring): Python's
    ``csv`` module, streaming, and :data:`NUMBER` on every selected cell.
    Parameters and result as :func:`read_number_table`.
    """
    widths = [len(names)] if widths is None else list(widths)
    _check_scan(_Scan(path), where)
    values = array("d")
    try:
        with open(path, newline="", encoding="utf-8-sig") as handle:
            reader = csv.reader(handle)
            header = next(reader, None)
            if header is None:
                raise ValueError(f"{where}: the file is empty (no header, no data).")
            header = _check_header(header, where)
            indices = column_indices(header, names, where)
            n_rows, blank = 0, None
            for row in reader:
                lineno = reader.line_num
                if not row:
                    blank = lineno if blank is None else blank
                    continue
                if blank is not None:
                    raise ValueError(f"{where}: line {blank} is empty.")
                _check_fields(row, len(header), lineno, where)
                for i, name in zip(indices, names):
                    cell = row[i]
                    if NUMBER.fullmatch(cell) is None:
                        raise _cell_error(cell, lineno, name, where)
                    value = float(cell)
                    if value in (np.inf, -np.inf):
                        raise ValueError(
                            f"{where}: line {lineno}, column {name!r}: value "
                            f"{cell!r} is not finite (it overflows float64)."
                        )
                    values.append(value)
                n_rows += 1
    except UnicodeDecodeError:
        raise _decode_error(where) from None
    except csv.Error as exc:
        raise ValueError(f"{where}: malformed CSV ({exc}).") from None
    if n_rows == 0:
        raise ValueError(f"{where}: the file has a header but no samples.")
    table = np.frombuffer(values, dtype=np.float64).reshape(n_rows, len(names))
    return _split(table, widths)


def _split(table, widths):
    """C-contiguous copies of consecutive column groups of ``table``."""
    bounds = np.cumsum([0, *widths])
    return [np.array(table[:, a:b], order="C") for a, b in zip(bounds[:-1], bounds[1:])]


class _Scan:
    """What one pass over the raw bytes of a CSV file tells."""

    def __init__(self, path):
        self.header = b""
        self.plain = True  # every data byte in _NUMBER_BYTES
        self.lines = self.commas = 0
        self.blank = True  # only whitespace so far
        self.last = b""
        with open(path, "rb") as handle:
            head = handle.read(_BLOCK)
            if head.startswith(_BOM):
                head = head[len(_BOM):]
            # the header: up to the first line end
            while True:
                cut = min((i for i in (head.find(b"\n"), head.find(b"\r")) if i >= 0),
                          default=-1)
                if cut >= 0:
                    break
                more = handle.read(_BLOCK)
                if not more:
                    cut = len(head)
                    break
                head += more
            # the data from the header's line end on: counted once, below
            self.header, block = head[:cut], head[cut:]
            self.blank = not self.header.strip()
            self.last = self.header[-1:]
            previous = b""
            while block:
                self._add(block, previous)
                previous = block[-1:]
                block = handle.read(_BLOCK)
            self.lines = max(self.lines - 1, 0)  # data lines only

    def _add(self, block, previous):
        if self.plain and block.translate(None, _NUMBER_BYTES):
            self.plain = False
        if self.blank and block.strip():
            self.blank = False
        crlf = block.count(b"\r\n") + (previous == b"\r" and block[:1] == b"\n")
        self.lines += block.count(b"\n") + block.count(b"\r") - crlf
        self.commas += block.count(b",")
        self.last = block[-1:]


def _check_scan(scan, where):
    if scan.blank:
        raise ValueError(f"{where}: the file is empty (no header, no data).")
    if scan.last not in (b"\n", b"\r"):
        raise ValueError(f"{where}: the last line has no line end (truncated file?).")
    return scan


def read_number_table(path, names, where, widths=None):
    """Read the columns ``names`` of a CSV file as float64, strictly and fast.

    Same result and same errors as :func:`strict_number_table`. The memory
    needed is the returned arrays plus one block of the file.

    Parameters
    ----------
    path : path-like
        The CSV file.
    names : list of str
        Columns to return, in this order (the file's header names them in any
        order; other columns are ignored).
    where : str
        How error messages name the file.
    widths : list of int, default=None
        Return the columns as separate C-contiguous arrays of these numbers
        of columns (summing to ``len(names)``); default: one array.

    Returns
    -------
    parts : list of ndarray of shape (n_rows, width)
    """
    widths = [len(names)] if widths is None else list(widths)
    scan = _check_scan(_Scan(path), where)
    parts = None
    if scan.plain and b'"' not in scan.header:
        try:
            header = scan.header.decode("utf-8")
        except UnicodeDecodeError:
            raise _decode_error(where) from None
        header = _check_header(header.split(","), where)
        indices = column_indices(header, names, where)
        if scan.lines and scan.commas == (len(header) - 1) * scan.lines:
            parts = _pandas_table(path, len(header), indices, scan.lines, widths)
    if parts is None:  # a problem to name, or a file pandas cannot be trusted on
        return strict_number_table(path, names, where, widths)
    return parts


def _pandas_table(path, n_columns, indices, n_rows, widths):
    """The selected columns read by pandas in blocks into preallocated
    arrays, or None if anything is off (the strict reader then decides)."""
    parts = [np.empty((n_rows, width)) for width in widths]
    targets = [(part, j) for part in parts for j in range(part.shape[1])]
    row = 0
    try:
        with pd.read_csv(
            path, header=None, skiprows=1, names=list(range(n_columns)),
            dtype=np.float64, na_filter=False, **_EXACT_FLOATS,
            skip_blank_lines=False, engine="c", encoding="utf-8",
            chunksize=_ROWS_PER_BLOCK,
        ) as reader:
            for chunk in reader:
                k = chunk.shape[0]
                if row + k > n_rows or chunk.shape[1] != n_columns:
                    return None
                for i, (part, j) in zip(indices, targets):
                    part[row:row + k, j] = chunk[i].to_numpy()
                row += k
    except (ValueError, pd.errors.ParserError, UnicodeDecodeError):
        return None
    if row != n_rows or not all(np.isfinite(part).all() for part in parts):
        return None
    return parts
