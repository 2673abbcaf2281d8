"""Text files as their byte-order mark says they are written: the scenario, sweep and log readers.

A file is UTF-8 unless it starts with a byte-order mark. Windows tools write "Unicode" text as
UTF-16 with one -- Windows PowerShell 5's ``>`` and ``Out-File`` (``drillsim scenario show
default > my.yaml``), Notepad's and Excel's "Unicode" -- and UTF-8 with one (Notepad, Excel's
"CSV UTF-8"). Line ends are read as Python's text mode reads them: ``\\r\\n`` and ``\\r`` are
``\\n``.
"""

from __future__ import annotations

import codecs
import re
from pathlib import Path

__all__ = ["decimal_point", "read_text"]

#: A number written with a decimal comma, as a spreadsheet in a continental-European locale
#: writes it ("1000,5"; no thousands separators).
_DECIMAL_COMMA = re.compile(r"[+-]?\d+,\d+(?:[eE][+-]?\d+)?")

#: Byte-order marks and their codecs, the longer first (UTF-32 LE's begins with UTF-16 LE's).
_BOMS = (
    (codecs.BOM_UTF32_LE, "utf-32"),
    (codecs.BOM_UTF32_BE, "utf-32"),
    (codecs.BOM_UTF8, "utf-8-sig"),
    (codecs.BOM_UTF16_LE, "utf-16"),
    (codecs.BOM_UTF16_BE, "utf-16"),
)


def read_text(path, fallback: str | None = None) -> str:
    """The text of a file: by its byte-order mark, else UTF-8, else ``fallback`` if given.

    Parameters
    ----------
    path : str or Path
        The file.
    fallback : str, optional
        A codec for a file without a mark that is not UTF-8 (``"latin-1"`` for logs written
        by older rig software); without one such a file raises.

    Raises
    ------
    OSError
        As :meth:`pathlib.Path.read_bytes`.
    UnicodeDecodeError
        The bytes are not text in the codec chosen; its message names the codec and the
        position.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "s.yaml"
    >>> _ = p.write_bytes("name: süd\\r\\n".encode("utf-16"))  # a BOM, then UTF-16
    >>> read_text(p)
    'name: süd\\n'
    """
    data = Path(path).read_bytes()
    for bom, codec in _BOMS:
        if data.startswith(bom):
            text = data.decode(codec)
            break
    else:
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError:
            if fallback is None:
                raise
            text = data.decode(fallback)
    return text.replace("\r\n", "\n").replace("\r", "\n")


def decimal_point(cell: str) -> str:
    """A table cell with its decimal comma made a point (``"1000,5"`` -> ``"1000.5"``), for a
    table whose separator is not the comma; any other cell as it is.

    >>> decimal_point(" -2,5e1 "), decimal_point("1,000,000"), decimal_point("Sørvest")
    ('-2.5e1', '1,000,000', 'Sørvest')
    """
    text = cell.strip()
    return text.replace(",", ".") if _DECIMAL_COMMA.fullmatch(text) else cell
