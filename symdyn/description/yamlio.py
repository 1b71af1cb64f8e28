"""Safe YAML reading for robot descriptions.

The document is *composed* with PyYAML's safe loader (no object is ever
constructed from a tag) and converted here node by node, which lets us

* refuse every tag that is not a plain YAML type (``!!python/...``, ``!foo``),
* refuse duplicate mapping keys (PyYAML silently keeps the last one),
* bound alias expansion ("billion laughs") and refuse recursive aliases,
* remember the line of every field for error messages.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import yaml

from ..errors import SymdynError

__all__ = ["Document", "read_yaml", "MAX_FILE_BYTES", "MAX_NODES"]

MAX_FILE_BYTES = 1 << 20  # 1 MiB: far beyond any real robot
MAX_NODES = 100_000  # nodes after alias expansion

_PLAIN_TAGS = {"tag:yaml.org,2002:" + t for t in ("str", "int", "float", "bool", "null", "seq", "map")}


@dataclass
class Document:
    """Plain Python data of a YAML document and the line of each field path."""

    data: object
    lines: dict[str, int] = field(default_factory=dict)

    def line(self, path: str) -> int | None:
        """Line of ``path`` or of its nearest enclosing field."""
        while True:
            if path in self.lines:
                return self.lines[path]
            if not path:
                return None
            cut = max(path.rfind("."), path.rfind("["))
            path = path[:cut] if cut > 0 else ""


_INT, _FLOAT = "tag:yaml.org,2002:int", "tag:yaml.org,2002:float"
#: the only number forms a description may use (ASCII digits, no underscores, bases or sexagesimals)
_PLAIN_NUMBER = re.compile(
    r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)"
)
# (.inf and .nan are read, then refused as not finite with their own message)


def join_path(base: str, key: str | int) -> str:
    """links[0].mass; a key with spaces, control characters or path punctuation is quoted
    (links[0]['a b'], ['\\n']) so that a path is always one unambiguous line."""
    if isinstance(key, int):
        return f"{base}[{key}]"
    if (
        not isinstance(key, str)
        or key == ""
        or any(ch.isspace() or not ch.isprintable() or ch in ".[]'\"" for ch in key)
    ):
        return f"{base}[{key!r}]"
    return f"{base}.{key}" if base else key


def decode(raw: bytes, file: str) -> str:
    if len(raw) > MAX_FILE_BYTES:
        raise SymdynError(file, "", f"file too large ({len(raw)} bytes, at most {MAX_FILE_BYTES})")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise SymdynError(
            file, f"line {line}", f"not valid UTF-8 text (byte 0x{raw[exc.start]:02x})", line=line
        ) from None
    return text.removeprefix("\ufeff")


def read_yaml(text: str, file: str) -> Document:
    """Compose and convert one YAML document; raise SymdynError on any problem."""
    if len(text.encode("utf-8", "surrogatepass")) > MAX_FILE_BYTES:
        raise SymdynError(file, "", f"file too large (at most {MAX_FILE_BYTES} bytes)")
    if "\x00" in text:
        raise SymdynError(file, "", "not a text file (contains NUL bytes)")
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        where = f"line {line}" if line else ""
        problem = exc.problem or exc.context or "invalid YAML"
        raise SymdynError(file, where, f"YAML syntax error: {problem}", line=line) from None
    except yaml.YAMLError as exc:  # pragma: no cover - PyYAML raises marked errors
        raise SymdynError(file, "", f"YAML error: {str(exc).splitlines()[0]}") from None
    except RecursionError:
        raise SymdynError(file, "", "YAML nested too deeply") from None
    if node is None:
        raise SymdynError(file, "", "empty file (expected a robot description starting with 'symdyn: 1')")
    doc = Document(None)
    converter = _Converter(file, doc.lines)
    doc.data = converter.convert(node, "", 0)
    return doc


class _Converter:
    MAX_DEPTH = 64

    def __init__(self, file: str, lines: dict[str, int]):
        self.file = file
        self.lines = lines
        self.count = 0
        self.active: set[int] = set()
        self.scalars = yaml.SafeLoader("")  # only its scalar constructors are used

    def fail(self, node: yaml.Node, path: str, message: str) -> SymdynError:
        line = node.start_mark.line + 1
        return SymdynError(self.file, path or f"line {line}", message, line=line)

    def convert(self, node: yaml.Node, path: str, depth: int) -> object:
        self.count += 1
        if self.count > MAX_NODES:
            raise self.fail(node, path, f"document too large (more than {MAX_NODES} nodes after expanding aliases)")
        if depth > self.MAX_DEPTH:
            raise self.fail(node, path, "YAML nested too deeply")
        if node.tag not in _PLAIN_TAGS:
            tag = node.tag.replace("tag:yaml.org,2002:", "!!")
            if node.tag.startswith("tag:yaml.org,2002:") and "python" not in node.tag:
                raise self.fail(
                    node, path, f"unsupported YAML value of type {tag} (write numbers, names or quoted strings)"
                )
            raise self.fail(node, path, f"YAML tags are not allowed (found {tag})")
        self.lines.setdefault(path, node.start_mark.line + 1)
        if isinstance(node, yaml.ScalarNode):
            if node.tag in (_INT, _FLOAT) and not _PLAIN_NUMBER.fullmatch(node.value):
                # YAML 1.1 also reads 1_0 as 10, 1:30 as 90, 0x1f, 0o17, .inf: numbers must be plain
                raise self.fail(
                    node, path, f"invalid number {node.value[:40]!r}: write a plain decimal number (digits, '.', 'e')"
                )
            try:
                return self.scalars.construct_object(node)
            except (ValueError, yaml.YAMLError) as exc:
                raise self.fail(node, path, f"invalid value {node.value[:40]!r} ({exc})") from None
        if id(node) in self.active:
            raise self.fail(node, path, "recursive YAML alias")
        self.active.add(id(node))
        try:
            if isinstance(node, yaml.SequenceNode):
                return [self.convert(item, join_path(path, i), depth + 1) for i, item in enumerate(node.value)]
            result: dict[str, object] = {}
            for key_node, value_node in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    raise self.fail(key_node, path, "YAML merge keys ('<<') are not allowed")
                if not isinstance(key_node, yaml.ScalarNode) or key_node.tag != "tag:yaml.org,2002:str":
                    raise self.fail(
                        key_node,
                        path,
                        "keys must be names, got "
                        f"{key_node.value if isinstance(key_node, yaml.ScalarNode) else 'a collection'!r}",
                    )
                key = key_node.value
                sub = join_path(path, key)
                if key in result:
                    raise self.fail(key_node, sub, f"duplicate key {key!r}")
                self.lines[sub] = key_node.start_mark.line + 1
                result[key] = self.convert(value_node, sub, depth + 1)
            return result
        finally:
            self.active.discard(id(node))
