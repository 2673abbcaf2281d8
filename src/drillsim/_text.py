"""Text files as their byte-order mark says they are written, and YAML and JSON that hold each
key once: the scenario, sweep and log readers.

A file is UTF-8 unless it starts with a byte-order mark. Windows tools write "Unicode" text as
UTF-16 with one -- Windows PowerShell 5's ``>`` and ``Out-File`` (``drillsim scenario show
default > my.yaml``), Notepad's and Excel's "Unicode" -- and UTF-8 with one (Notepad, Excel's
"CSV UTF-8"). Line ends are read as Python's text mode reads them: ``\\r\\n`` and ``\\r`` are
``\\n``.

YAML and JSON allow a mapping to hold a key once (YAML 1.2, 3.2.1.1; RFC 8259 says the
names "SHOULD be unique"), and their Python readers keep the last of two silently: a
scenario edited by adding ``density: 1.5 sg`` below the old line would drill with the new
value and no word. :func:`load_yaml` and :func:`load_json` refuse the second, naming the key
and both lines.
"""

from __future__ import annotations

import codecs
import json
import re
from pathlib import Path

import yaml

__all__ = [
    "DuplicateKeyError",
    "decimal_point",
    "load_json",
    "load_yaml",
    "read_text",
    "sniff_delimiter",
]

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


def sniff_delimiter(header: str, default: str | None = ",") -> str | None:
    """A table's separator, from its header line: the one of ``,`` ``;`` and tab it holds most
    of (the comma on a tie), ``default`` where it holds none. A spreadsheet in a locale whose
    decimal mark is the comma writes ``;``, and Excel's "Unicode text" a tab.

    >>> sniff_delimiter("MD [m];Inc [deg];Azi [deg]"), sniff_delimiter("MD Inc Azi", None)
    (';', None)
    """
    counts = {d: header.count(d) for d in (",", ";", "\t")}
    best = max(counts, key=counts.get)
    if counts[best] == 0:
        return default
    return best if counts[best] > counts[","] else ","


def decimal_point(cell: str) -> str:
    """A table cell with its decimal comma made a point (``"1000,5"`` -> ``"1000.5"``), for a
    table whose separator is not the comma; any other cell as it is.

    >>> decimal_point(" -2,5e1 "), decimal_point("1,000,000"), decimal_point("Sørvest")
    ('-2.5e1', '1,000,000', 'Sørvest')
    """
    text = cell.strip()
    return text.replace(",", ".") if _DECIMAL_COMMA.fullmatch(text) else cell


class DuplicateKeyError(ValueError):
    """A JSON object that holds a name twice (the message names it)."""


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key a mapping already holds."""


def _unique_mapping(loader, node, deep=False):
    seen = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue  # ``<<: *anchor``: the keys written beside it may override what it brings
        key = loader.construct_object(key_node, deep=deep)
        try:
            first = seen.setdefault(key, key_node.start_mark)
        except TypeError:  # unhashable: the base constructor says so
            continue
        if first is not key_node.start_mark:
            raise yaml.constructor.ConstructorError(
                "while reading a mapping",
                node.start_mark,
                f"found the key {key!r} a second time (first on line {first.line + 1}); a "
                "mapping holds each key once -- remove one",
                key_node.start_mark,
            )
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _unique_mapping)


def load_yaml(text: str):
    """``yaml.safe_load(text)``, except that a mapping holding a key twice is refused.

    Raises
    ------
    yaml.YAMLError
        As :func:`yaml.safe_load`; a repeated key is a ``ConstructorError`` naming it and the
        lines of both.

    Examples
    --------
    >>> load_yaml("mud: {density: 1.2 sg}")
    {'mud': {'density': '1.2 sg'}}
    >>> load_yaml("mud:\\n  density: 1.2 sg\\n  density: 1.5 sg\\n")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    yaml.constructor.ConstructorError: while reading a mapping
    ...found the key 'density' a second time (first on line 2)...
    """
    return yaml.load(text, Loader=_UniqueKeyLoader)


def _unique_pairs(pairs):
    out = {}
    for key, value in pairs:
        if key in out:
            raise DuplicateKeyError(f"the key {key!r} is given twice in one object; remove one")
        out[key] = value
    return out


def load_json(text: str):
    """``json.loads(text)``, except that an object holding a name twice is refused
    (:class:`DuplicateKeyError`, a ValueError naming it)."""
    return json.loads(text, object_pairs_hook=_unique_pairs)


def plot_text(text: str) -> str:
    r"""``text`` as matplotlib draws it literally: its dollar signs escaped.

    matplotlib reads a text with a pair of ``$`` as mathtext: a formation named
    ``Sand $50$`` was drawn with an italic 50, and one named ``Hod $\frac$`` stopped the
    end-of-well report with a parse error. Names of the scenario's go through this.

    >>> plot_text("Sand $50$")
    'Sand \\$50\\$'
    """
    return text.replace("$", r"\$")
