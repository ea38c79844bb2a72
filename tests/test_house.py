"""The house rules of the package that import-linter does not check (issue 20):

* no import cycle among crankfe's modules, counting imports made inside functions
  (``TYPE_CHECKING`` blocks, annotations only, are not imports);
* no private name (``_x``) imported from another module;
* core's modules import each other by absolute name, which the cache key's walk of the
  condensation's imports (:func:`crankfe.core.reduction.store.formulation_modules`) reads;
* at most 12 modules directly in ``crankfe/core/``, each room opening with a docstring.
"""

from __future__ import annotations

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parent.parent / "crankfe"


def _modules() -> dict[str, Path]:
    out = {}
    for path in PKG.rglob("*.py"):
        parts = path.relative_to(PKG.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


MODULES = _modules()


def _imports(name: str) -> list[tuple[ast.ImportFrom | ast.Import, str, str | None]]:
    """(node, imported module, imported name) of every run-time import in ``name``."""
    path = MODULES[name]
    tree = ast.parse(path.read_text())
    typing_only = {
        id(sub)
        for node in ast.walk(tree)
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)
        for sub in ast.walk(node)
    }
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = []
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.Import):
            out += [(node, a.name, None) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(up) + (f".{base}" if base else "")
            for a in node.names:
                sub = f"{base}.{a.name}"
                out.append((node, sub if sub in MODULES else base, a.name))
    return out


def _graph() -> dict[str, set[str]]:
    return {m: {t for _, t, _ in _imports(m) if t in MODULES and t != m} for m in MODULES}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while (w := stack.pop()) != v:
                comp.append(w)
            if comp:
                out.append(sorted([v, *comp]))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_the_cycle_finder_finds_a_cycle() -> None:
    """The finder itself: a → b → c → a and a lone d give one cycle of three."""
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == [["a", "b", "c"]]


def test_no_import_cycle_counting_imports_inside_functions() -> None:
    assert _cycles(_graph()) == []


def test_no_private_name_is_imported_from_another_module() -> None:
    bad = [
        f"{m} imports {n} from {t}"
        for m in MODULES
        for _, t, n in _imports(m)
        if t in MODULES and t != m and n and n.startswith("_") and not n.startswith("__")
    ]
    assert bad == []


def test_core_imports_itself_by_absolute_name() -> None:
    bad = [
        f"{m}: from {'.' * node.level}{node.module or ''} import …"
        for m in MODULES
        if m.startswith("crankfe.core")
        for node, _, _ in _imports(m)
        if isinstance(node, ast.ImportFrom) and node.level
    ]
    assert bad == []


def test_core_is_in_rooms() -> None:
    core = PKG / "core"
    loose = [p.name for p in core.glob("*.py") if p.name != "__init__.py"]
    assert len(loose) <= 12, loose
    rooms = [p for p in core.iterdir() if (p / "__init__.py").is_file()]
    assert len(rooms) >= 5
    for room in rooms:
        doc = ast.get_docstring(ast.parse((room / "__init__.py").read_text()))
        assert doc and len(doc.splitlines()) == 1, room.name
