"""docs/TRACEABILITY.md: one row per label of the paper (paper/labels.json), naming what
covers it, found in the code (``python tools/traceability.py``).

Coverage is read, never written by hand: spec functions whose docstrings cite the label,
tests whose source cites it, the formal checks of proofs/manifest.json and the claims of
blank_traffic.search.registry (when importable) whose labels cite it, the vector fields
that exercise it (``VECTOR_FIELDS``), and the errata of docs/ERRATA.md whose sections cite
it.  A label may be cited by its own name, ``(e:maps)``, or by its printed name,
``Theorem 2.1``, ``Lemma 3.1``, ``Fig. 4``.  Only the reasons a label is not covered are
written here (``NOT_COVERED``).
"""

from __future__ import annotations

import ast
import json
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

ARXIV = "arXiv:math/0408240"
ROOT = Path(__file__).resolve().parent.parent
#: Packages whose docstrings may cite labels (the folders in the repository).
PACKAGES = (
    "spec",
    "support",
    "impl",
    "proofs",
    "reference",
    "blank_traffic",
    "search",
    "experiments",
)

LABEL_RE = re.compile(r"(?<![\w/.])((?:e|eq|ineq|l|t|f|ex|s):[A-Za-z0-9]+(?:-+[A-Za-z0-9]+)*)")
NAMED_RE = re.compile(r"\b(Theorem|Lemma|Corollary|Fig\.|Figure|Section) ?~?(\d+(?:\.\d+)?)\b")
#: A printed name with its label in parentheses, "Lemma 2.2 (l:vel-lim)": both must agree.
PAIR_RE = re.compile(
    r"\b(Theorem|Lemma|Corollary|Fig\.|Figure) ?(\d+(?:\.\d+)?) \(("
    + LABEL_RE.pattern[len(r"(?<![\w/.])(") : -1]
    + r"|av-speed-den)\)"
)

#: The vector fields and the labels they exercise (file, field as in vectors/schema.json).
VECTOR_FIELDS: dict[tuple[str, str], tuple[str, ...]] = {
    ("ring.json", "T"): ("e:maps", "e:adm-pos"),
    ("line.json", "T"): ("e:maps", "e:adm-pos"),
    ("ring.json", "Tk"): ("e:maps",),
    ("line.json", "Tk"): ("e:maps",),
    ("ring.json", "jams"): ("e:jam-def1", "e:jam-def2"),
    ("line.json", "jams"): ("e:jam-def1", "e:jam-def2"),
    ("ring.json", "travel"): ("l:vel-lim",),
    ("line.json", "travel"): ("l:vel-lim",),
    ("ring.json", "timeAverageVelocity"): ("l:vel-lim",),
    ("ring.json", "density"): ("e:den-fin",),
    ("ring.json", "fundamentalDiagram"): ("e:00", "av-speed-den", "l:ub-free", "ineq:vel-low"),
    ("line.json", "weights"): ("eq:weight-seg", "e:weight"),
    ("line.json", "jamDetails.lifetime"): ("e:life-def",),
    ("line.json", "jamDetails.basinByDynamics"): ("t:life-time",),
    ("line.json", "jamDetails.basinCorrected"): ("t:life-time", "e:life-time"),
    ("line.json", "jamDetails.basinShifted"): ("t:life-time", "eq:life-time-h", "e:life-time"),
    ("line.json", "jamDetails.basinPrinted"): (
        "t:life-time",
        "eq:life-time-h",
        "eq:life-cond",
        "e:life-time",
    ),
    ("signed.json", "literal"): ("e:adm", "e:dyn-adm1", "e:dyn-adm2", "e:adm-cor1", "e:adm-cor2"),
    ("signed.json", "figure"): ("e:adm", "e:dyn-adm1", "e:dyn-adm2", "e:adm-cor1", "e:adm-cor2"),
    ("signed.json", "flag Fig2"): ("ex:model-dyn",),
    ("line.json", "flag Fig2"): ("ex:model-dyn",),
    ("line.json", "flag Fig4"): ("ex:BA-dyn",),
}

#: Why a label has no check, vector or test; shown only while nothing covers it (the claims
#: column depends on whether blank_traffic.search is in the build, so a reason for a label
#: the claims cover is not an error).
NOT_COVERED = {
    "s:setup": "a section heading; its statements are traced by their own labels",
    "s:stability": "a section heading; its statements are traced by their own labels",
    "appendix": "a section heading (an alternative proof of Lemma 3.3)",
    "f:free-motion": "a schematic picture of two particles, no configuration to replay",
    "f:averages": "a schematic plot of S_{k,l} in the proof of Theorem 4.1, no data",
    "f:dyn-jams": "a schematic picture of jams and gaps, no data",
    "e:qq": "the name of the pair (e:dyn-adm1), (e:dyn-adm2); traced there",
    "e:den-ul": "densities of infinite configurations (lim sup, lim inf): no finite form",
    "e:def-reg-holes": "Reg(x), a lim sup over an infinite configuration: no finite form",
    "e:def-reg-gaps": "a lim sup over the gaps of an infinite configuration: no finite form",
    "e:vel-reg": "an identity in the proof of Lemma 3.3 with defects D of infinite "
    "configurations: no finite form",
    "e:part-def": "an identity inside the proof of Lemma 3.3; not a statement of its own",
    "eq:vel-av": "Lemma 3.3's bound for infinite ultimately jammed configurations",
    "eq:av-vel-per": "a step of the appendix's proof with an O(1/t) term: no exact finite form",
    "eq:weight-jump": "the proof's reformulation of (eq:life-time-h) through phi",
    "l:hole-per": "holes of an infinite configuration with an infinite basin",
    "l:vel-jammmed": "limits of infinite ultimately jammed configurations",
    "l:reg-necessity": "a statement about non-regular infinite configurations",
    "l:nec-in-many-jams": "infinitely many infinite life-time jams: no finite form",
    "l:reg-prop": "Reg(x) of infinite configurations",
    "l:01--10": "an infinite configuration with rho_- = 0, rho_+ = 1",
    "t:stability": "an open neighbourhood of an infinite configuration",
    "l:reg-density": "block lengths of infinite configurations",
}


@dataclass(frozen=True)
class Label:
    label: str
    kind: str
    name: str
    line: int
    text: str


def load_labels() -> tuple[str, list[Label]]:
    """(arXiv id, labels) from paper/labels.json (shipped with the package)."""
    data = json.loads(resources.files("blank_traffic.paper").joinpath("labels.json").read_text())
    return data["paper"], [Label(**entry) for entry in data["labels"]]


# --- extraction from the LaTeX source (run once to write labels.json) ---------------------


def kind_of(label: str, env: str | None) -> str:
    if env in ("theorem", "lemma", "corollary"):
        return env
    if env == "figure":
        return "figure"
    if label.startswith("s:") or label == "appendix":
        return "section"
    return "equation"


def extract_labels(tex: str) -> list[dict[str, Any]]:
    """Every \\label of the paper, with its kind and printed name (Theorem 2.1, Fig. 4,
    Section 3; equations by their label), the line, and the start of its text."""
    labels: list[dict[str, Any]] = []
    section = 0
    counters = {"theorem": 0, "lemma": 0}
    figure = 0
    env: str | None = None
    pattern = re.compile(
        r"\\section\*?\{|\\begin\{(theorem|lemma|corollary|figure)\}|\\[Bb]fig\(|"
        r"\\(?:label|beq|beaq)\{([^}#]+)\}"
    )
    lines = tex.splitlines()
    for number, line in enumerate(lines, start=1):
        if line.lstrip().startswith("\\def"):
            continue
        for match in pattern.finditer(line):
            token = match.group(0)
            if token.startswith("\\section"):
                if not token.startswith("\\section*"):
                    section += 1
                    counters = {"theorem": 0, "lemma": 0}
                env = "section"
            elif match.group(1) in ("theorem", "lemma", "corollary"):
                env = match.group(1)
                counters["theorem" if env == "theorem" else "lemma"] += 1
            elif match.group(1) == "figure" or token.lower().startswith("\\bfig("):
                figure += 1
                env = "figure"
            elif match.group(2):
                label = match.group(2)
                kind = kind_of(label, env if not token.startswith("\\be") else None)
                if kind == "section":
                    name = f"Section {section}"
                elif kind == "figure":
                    name = f"Fig. {figure}"
                elif kind == "equation":
                    name = f"({label})"
                else:
                    count = counters["theorem" if kind == "theorem" else "lemma"]
                    name = f"{kind.capitalize()} {section}.{count}"
                window = (
                    lines[number - 3 : number]
                    if kind == "figure"
                    else lines[number - 1 : number + 2]
                )
                text = " ".join(" ".join(window).split())  # a figure's label ends its caption
                labels.append(
                    {"label": label, "kind": kind, "name": name, "line": number, "text": text[:160]}
                )
                if kind != "figure":
                    env = None
    return labels


def labels_document(tex: str) -> dict[str, Any]:
    return {
        "paper": ARXIV,
        "source": "M. Blank, Hysteresis phenomenon in deterministic traffic flows, "
        "J. Stat. Phys. 120 (2005) 627 (LaTeX source, as on arXiv)",
        "comment": "Every \\label of the paper, extracted by blank_traffic.reference.trace."
        "extract_labels; the one unlabelled corollary (Corollary 3.5) and the unlabelled "
        "definitions of V^time and V^space in Section 2 have no row.",
        "labels": extract_labels(tex),
    }


# --- citations in the code ----------------------------------------------------------------


def citations(text: str, labels: list[Label]) -> tuple[set[str], set[str]]:
    """(labels cited in ``text``, citations that name no label of the paper)."""
    by_name = {lab.name: lab.label for lab in labels}
    name_of = {lab.label: lab.name for lab in labels}
    known = {lab.label for lab in labels}
    found: set[str] = set()
    unknown: set[str] = set()
    for match in PAIR_RE.finditer(text):
        word = "Fig." if match.group(1) in ("Fig.", "Figure") else match.group(1)
        name, label = f"{word} {match.group(2)}", match.group(3)
        if label in known and name_of[label] != name:
            unknown.add(f"{name} ({label}): the paper numbers it {name_of[label]}")
        # the label decides; the name is not read again below
        text = (
            text[: match.start()]
            + " " * (match.start(3) - 1 - match.start())
            + text[match.start(3) - 1 :]
        )
    for match in LABEL_RE.finditer(text):
        (found if match.group(1) in known else unknown).add(match.group(1))
    for match in NAMED_RE.finditer(text):
        word = "Fig." if match.group(1) in ("Fig.", "Figure") else match.group(1)
        name = f"{word} {match.group(2)}"
        if name in by_name:
            found.add(by_name[name])
        elif word != "Section":
            unknown.add(name)
    if re.search(r"(?<![\w-])av-speed-den(?![\w-])", text):
        found.add("av-speed-den")  # the one label without a prefix that a text may cite
    return found, unknown


def python_files(folder: str) -> list[Path]:
    base = ROOT / folder
    return sorted(base.rglob("*.py")) if base.is_dir() else []


def docstrings(path: Path) -> Iterator[tuple[str, str]]:
    """(qualified name, docstring) of the module and of every class and function in it."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    module = path.stem
    doc = ast.get_docstring(tree)
    if doc:
        yield module, doc

    def walk(node: ast.AST, prefix: str) -> Iterator[tuple[str, str]]:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                name = f"{prefix}.{child.name}"
                text = ast.get_docstring(child)
                if text:
                    yield name, text
                yield from walk(child, name)

    yield from walk(tree, module)


def spec_functions(labels: list[Label]) -> dict[str, set[str]]:
    """label -> the spec functions whose docstrings cite it (``spec.step`` when exported,
    else ``spec.<module>.<name>``)."""
    import blank_traffic.spec as spec

    exported = set(spec.__all__)
    out: dict[str, set[str]] = {}
    for path in python_files("spec"):
        for qualname, doc in docstrings(path):
            if "." not in qualname:
                continue
            name = qualname.split(".", 1)[1]
            shown = f"spec.{name}" if name in exported else f"spec.{qualname}"
            for label in citations(doc, labels)[0]:
                out.setdefault(label, set()).add(shown)
    return out


def unknown_docstring_citations(labels: list[Label]) -> dict[str, set[str]]:
    """Citations in docstrings of the project's packages that name no label of the paper."""
    out: dict[str, set[str]] = {}
    for folder in PACKAGES:
        for path in python_files(folder):
            for qualname, doc in docstrings(path):
                bad = citations(doc, labels)[1]
                if bad:
                    out[f"{path.relative_to(ROOT)}:{qualname}"] = bad
    return out


def registry_problems(labels: list[Label]) -> dict[str, set[str]]:
    """Citations in the claims' labels (when the registry is importable) that name no
    label of the paper, or pair a printed name with another label."""
    try:
        from blank_traffic.search.registry import CLAIMS
    except Exception:  # another helper's package: absent or broken is "not importable"
        return {}
    out: dict[str, set[str]] = {}
    for claim in CLAIMS:
        bad = citations(str(getattr(claim, "label", "")), labels)[1]
        if bad:
            out[str(getattr(claim, "id", "?"))] = bad
    return out


def test_functions(labels: list[Label]) -> dict[str, set[str]]:
    """label -> tests (``tests/fast/<file>.py::name``, ``tests/slow/...``) whose source cites it."""
    out: dict[str, set[str]] = {}
    for path in python_files("tests"):
        if path.name == "test_reference_trace.py":  # it names labels as data, not as checks
            continue
        source = path.read_text(encoding="utf-8")
        tree = ast.parse(source)
        lines = source.splitlines()
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef) and node.name.startswith("test_"):
                first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
                text = "\n".join(lines[first - 1 : node.end_lineno])
                for label in citations(text, labels)[0]:
                    out.setdefault(label, set()).add(
                        f"{path.relative_to(ROOT).as_posix()}::{node.name}"
                    )
    return out


def formal_checks(labels: list[Label]) -> dict[str, set[str]]:
    """label -> ids of the checks of proofs/manifest.json, with their verdicts."""
    manifest = json.loads((ROOT / "proofs" / "manifest.json").read_text())
    out: dict[str, set[str]] = {}
    checks = [dict(e, id=e["check"]) for e in manifest["entries"] if e["engine"] == "symbolic"]
    for check in checks:
        for label in citations(check["label"], labels)[0]:
            out.setdefault(label, set()).add(f"{check['id']} ({check['verdict']})")
    return out


def registry_claims(labels: list[Label]) -> tuple[dict[str, set[str]], bool]:
    """label -> claim ids of blank_traffic.search.registry, and whether it was importable."""
    try:
        from blank_traffic.search.registry import CLAIMS
    except Exception:  # another helper's package: absent or broken is "not importable"
        return {}, False
    out: dict[str, set[str]] = {}
    for claim in CLAIMS:
        label_text = str(getattr(claim, "label", ""))
        for label in citations(label_text, labels)[0]:
            out.setdefault(label, set()).add(str(getattr(claim, "id", "?")))
    return out, True


def vector_fields(labels: list[Label]) -> dict[str, set[str]]:
    """label -> "file field (N tests)" for the fields of VECTOR_FIELDS present in the vectors."""
    from .vectors import load

    docs = load()
    out: dict[str, set[str]] = {}
    for (name, fieldname), cited in VECTOR_FIELDS.items():
        n = sum(
            1 for group in docs[name]["testGroups"] for t in group["tests"] if has(t, fieldname)
        )
        if n == 0:
            continue
        for label in cited:
            out.setdefault(label, set()).add(f"vectors/{name} {fieldname} ({n})")
    return out


def has(test: dict[str, Any], fieldname: str) -> bool:
    """Whether a vector test has the field (``flag X``: the flag; ``a.b``: in a list of a)."""
    if fieldname.startswith("flag "):
        return fieldname[5:] in test["flags"]
    head, _, rest = fieldname.partition(".")
    value = test["expected"].get(head)
    if not rest:
        return value is not None
    return isinstance(value, list) and any(rest in entry for entry in value)


def errata(labels: list[Label]) -> dict[str, set[str]]:
    """label -> errata ids (E1 ...) whose row in the table or section cites it."""
    text = (ROOT / "docs" / "ERRATA.md").read_text(encoding="utf-8")
    out: dict[str, set[str]] = {}
    for match in re.finditer(r"^\| (E\d+) \|(.*)$", text, re.M):
        for label in citations(match.group(2), labels)[0]:
            out.setdefault(label, set()).add(match.group(1))
    for match in re.finditer(r"^### (E\d+)\.(.*?)(?=^##)", text + "\n##", re.M | re.S):
        for label in citations(match.group(2), labels)[0]:
            out.setdefault(label, set()).add(match.group(1))
    return out


@dataclass
class Row:
    label: Label
    columns: dict[str, set[str]] = field(default_factory=dict)

    @property
    def covered(self) -> bool:
        return any(self.columns.values())


COLUMNS = ("spec", "tests", "checks", "claims", "vectors", "errata")


def rows() -> tuple[list[Row], bool]:
    _, labels = load_labels()
    claims, importable = registry_claims(labels)
    sources = {
        "spec": spec_functions(labels),
        "tests": test_functions(labels),
        "checks": formal_checks(labels),
        "claims": claims,
        "vectors": vector_fields(labels),
        "errata": errata(labels),
    }
    out = [Row(lab, {col: sources[col].get(lab.label, set()) for col in COLUMNS}) for lab in labels]
    return out, importable


def cell(items: set[str], limit: int = 6) -> str:
    def key(item: str) -> tuple[int, str]:
        digits = re.sub(r"\D", "", item)
        return (int(digits) if item.startswith("E") and digits else 0, item)

    shown = sorted(items, key=key)
    text = ", ".join(f"`{i}`" if not i.startswith("E") else i for i in shown[:limit])
    if len(shown) > limit:
        text += f" and {len(shown) - limit} more"
    return text or "—"


def render() -> str:
    """docs/TRACEABILITY.md."""
    arxiv, _ = load_labels()
    table, importable = rows()
    covered = sum(r.covered for r in table)
    lines = [
        "# Traceability: every label of the paper",
        "",
        f'M. Blank, "Hysteresis phenomenon in deterministic traffic flows", J. Stat. Phys. '
        f"120 (2005) 627, {arxiv}.  One row per `\\label` of the paper's LaTeX source "
        f"(`paper/labels.json`, {len(table)} labels, {covered} covered).  Generated by "
        "`python tools/traceability.py` from the code; `tests/fast/test_reference_trace.py` fails "
        "when this file is stale or when a docstring cites a label the paper does not have.",
        "",
        "Columns: **spec**, functions whose docstrings cite the label; **tests**, test "
        "functions whose source cites it; **checks**, formal checks of "
        "`proofs/manifest.json` (with their verdicts); **claims**, claims of "
        "`blank_traffic.search.registry`"
        + ("" if importable else " (not importable in this build: column empty)")
        + "; **vectors**, fields of `vectors/*.json` that exercise it (number of tests); "
        "**errata**, entries of `docs/ERRATA.md` that discuss it.  A label is cited by its "
        "own name, `(e:maps)`, or by its printed name, `Theorem 2.1`.",
        "",
    ]
    for row in table:
        lab = row.label
        title = lab.name if lab.kind == "equation" else f"{lab.name} ({lab.label})"
        lines.append(f"## {title}")
        lines.append("")
        lines.append(f"{lab.kind}, line {lab.line} of the source: `{lab.text[:110]}`")
        lines.append("")
        if row.covered:
            for col in COLUMNS:
                lines.append(f"- {col}: {cell(row.columns[col])}")
        else:
            lines.append(f"- not covered: {NOT_COVERED.get(lab.label, 'no reason recorded')}")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"
