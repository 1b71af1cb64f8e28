"""The README and docs/ do what they say: every fenced code block of README.md and docs/*.md is
exercised here (commands run, printed outputs compared with real ones, C and C++ compiled, Python
run or checked against the API, YAML loaded, usage lines held to the commands' options), every
relative link resolves, and the README stays short and starts with the two commands.

Blocks are claimed at import time, by the module-level constants below, so that
``test_every_block_is_exercised`` sees every claim whichever worker runs it."""

from __future__ import annotations

import functools
import os
import re
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml
from support.shared import ROOT

README = ROOT / "README.md"
DOCS = ROOT / "docs"
PAGES = (README, *sorted(DOCS.glob("*.md")))

QUICKSTART_TEXT = (
    "python3 -m venv .venv && .venv/bin/pip install -q . && "
    ".venv/bin/symdyn derive robots/planar_2r.yaml -o generated\n"
)
TEST_COMMAND_TEXT = (
    "python3 -m venv .venv && .venv/bin/pip install -q '.[test,plot,verify,casadi]' && .venv/bin/pytest -q\n"
)


@dataclass(frozen=True)
class Block:
    """One fenced code block: its page, offset, line, info string and text."""

    page: Path
    start: int
    line: int
    info: str
    text: str

    @property
    def where(self) -> str:
        return f"{self.page.relative_to(ROOT)}:{self.line}"


@functools.cache
def page_text(page: Path) -> str:
    return page.read_text()


@functools.cache
def blocks(page: Path = README) -> tuple[Block, ...]:
    """Every fenced block of a page, in order."""
    text = page_text(page)
    return tuple(
        Block(page, m.start(), text.count("\n", 0, m.start()) + 1, m.group(1), m.group(2))
        for m in re.finditer(r"^```(\w*)\n(.*?)^```", text, re.M | re.S)
    )


#: (page, offset) of every block a test exercises
CLAIMED: set[tuple[Path, int]] = set()

#: blocks no test runs, each with the reason (keep this tiny): {(page name, first line): reason}
ILLUSTRATIVE: dict[tuple[str, str], str] = {}


def claim(block: Block) -> Block:
    CLAIMED.add((block.page, block.start))
    return block


def nth_block(page: Path, k: int) -> Block:
    return claim(blocks(page)[k])


def block_after(page: Path, marker: str, info: str | None = None) -> Block:
    """The first block after the text `marker` (of info string `info`: "" is a plain block)."""
    at = page_text(page).index(marker)
    return claim(next(b for b in blocks(page) if b.start > at and (info is None or b.info == info)))


def next_block(block: Block) -> Block:
    found = blocks(block.page)
    return claim(found[found.index(block) + 1])


def claim_all(predicate) -> list[Block]:
    return [claim(b) for page in PAGES for b in blocks(page) if predicate(b)]


def commands(text: str) -> list[list[str]]:
    """The commands of a shell block, comments dropped, `.venv/bin/symdyn` and `$ symdyn` run
    with this interpreter."""
    out = []
    for line in text.replace("\\\n", " ").splitlines():
        line = line.removeprefix("$ ").strip()
        if not line or line.startswith("#"):
            continue
        words = shlex.split(line, comments=True)
        if words[0] in (".venv/bin/symdyn", "symdyn"):
            words = [sys.executable, "-m", "symdyn", *words[1:]]
        out.append(words)
    return out


def in_checkout(words: list[str]) -> list[str]:
    """The words with the checkout's files (robots/, docs/) by their absolute paths."""
    return [str(ROOT / w) if w.startswith(("robots/", "docs/")) else w for w in words]


def run(words: list[str], cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run(words, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def needs(tool: str | None, what: str):
    if tool is None:
        if os.environ.get("CI"):
            pytest.fail(f"{what} is required in CI")
        pytest.skip(f"no {what}")


def fresh_clone(tmp_path: Path) -> Path:
    """A clone of this checkout with its working tree as it is (uncommitted edits included) committed."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True, capture_output=True)
    listed = (
        subprocess.run(
            ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
            cwd=ROOT,
            capture_output=True,
            check=True,
        )
        .stdout.decode()
        .split("\0")
    )
    for name in filter(None, listed):
        src, dst = ROOT / name, clone / name
        if src.is_file():
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)
        elif dst.exists():  # deleted in the working tree
            dst.unlink()
    git = ["git", "-c", "user.name=test", "-c", "user.email=test@example.com"]
    subprocess.run([*git, "add", "-A"], cwd=clone, check=True, capture_output=True)
    subprocess.run(
        [*git, "commit", "-q", "--allow-empty", "-m", "working tree"], cwd=clone, check=True, capture_output=True
    )
    return clone


def porcelain(clone: Path) -> str:
    return subprocess.run(
        ["git", "status", "--porcelain"], cwd=clone, capture_output=True, text=True, check=True
    ).stdout


# -- the blocks, claimed at import --------------------------------------------------------------

DESCRIPTION, URDF_PAGE, CLI_PAGE = DOCS / "description.md", DOCS / "urdf.md", DOCS / "cli.md"
GENERATED, GRADING = DOCS / "generated-code.md", DOCS / "grading.md"

QUICKSTART, TEST_COMMAND = nth_block(README, 0), nth_block(README, 1)
WORKED_YAML = block_after(README, "## From YAML to a controller", "yaml")
WORKED_DECLARATIONS = block_after(README, "Among the functions of", "c")
WORKED_PROGRAM = block_after(README, "This program, `controller.c`", "c")
WORKED_BUILD = block_after(README, "This program, `controller.c`", "sh")
WORKED_OUTPUT = next_block(WORKED_BUILD)
TOUR_IMPORT = block_after(README, "**Import a URDF.**", "sh")
TOUR_CHECK = block_after(README, "**Check.**", "sh")
TOUR_SIMULATE = block_after(README, "**Simulate.**", "sh")
TOUR_LATEX = block_after(README, "**LaTeX.**", "sh")
TOUR_GRADE = block_after(README, "**Grade.**", "sh")
TOUR_TARGETS = block_after(README, "**Other targets.**", "sh")

URDF_STEPS = block_after(URDF_PAGE, "## From a URDF to a C header", "sh")
PANDA_SUMMARY = block_after(URDF_PAGE, "After writing, it prints the chain it took")
TREE_STEPS = block_after(URDF_PAGE, "## A hand, a dual-arm robot", "sh")
ALLEGRO_SUMMARY = next_block(TREE_STEPS)
FLOATING_STEPS = block_after(URDF_PAGE, "## Floating base", "bash")

VALIDATE_OUTPUT = block_after(CLI_PAGE, "It exits 0 when every file is valid")
VALIDATE_ERRORS = block_after(CLI_PAGE, "Invalid input gives one line")

FIELDS = block_after(DESCRIPTION, "## Every field at a glance", "yaml")
DESCRIPTION_EXAMPLES = claim_all(lambda b: b.page == DESCRIPTION and b.info == "yaml" and b != FIELDS)

REGENERATE = block_after(GENERATED, "## The committed outputs in `generated/`", "sh")
CPP_SNIPPET = block_after(GENERATED, "## C++ header", "cpp")
CASADI_SNIPPET = block_after(GENERATED, "## CasADi module", "python")

EXERCISE_FILE = block_after(GRADING, "## The equation file")
EXERCISE_GRADED = block_after(GRADING, "## Units")
HOMEWORK_FILE = block_after(GRADING, "A homework for the RP arm")
HOMEWORK_GRADED = next_block(HOMEWORK_FILE)

BENCHMARKS = block_after(DOCS / "performance.md", "## How to rerun them", "sh")
PIPELINE = block_after(DOCS / "architecture.md", "## The pipeline")

PYTHON_BLOCKS = claim_all(lambda b: b.info == "python")
USAGE_BLOCKS = claim_all(lambda b: b.info == "" and b.text.startswith("symdyn "))


# -- the page as a whole ------------------------------------------------------------------------


def test_the_readme_starts_with_the_two_commands_and_stays_short():
    first, second = blocks(README)[:2]
    assert (first.info, first.text) == ("sh", QUICKSTART_TEXT)
    assert (second.info, second.text) == ("sh", TEST_COMMAND_TEXT)
    text = page_text(README)
    assert text.index("```sh") < text.index("\n## ")
    assert len(text.splitlines()) <= 250
    # .ci/run runs exactly the README's test command
    assert "\n.venv/bin/pytest -q\n" in (ROOT / ".ci" / "run").read_text()


def test_every_block_is_exercised():
    """Every fenced block of README.md and docs/*.md is claimed by a test above, or listed as
    illustrative with its reason."""
    left = [
        b.where
        for page in PAGES
        for b in blocks(page)
        if (page, b.start) not in CLAIMED and (page.name, b.text.splitlines()[0]) not in ILLUSTRATIVE
    ]
    assert left == [], "blocks no test exercises"
    listed = {(page.name, b.text.splitlines()[0]) for page in PAGES for b in blocks(page)}
    assert set(ILLUSTRATIVE) <= listed, "ILLUSTRATIVE names a block that is gone"


def slug(heading: str) -> str:
    """GitHub's anchor of a heading."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def prose(page: Path) -> str:
    """A page without its fenced blocks."""
    return re.sub(r"^```\w*\n.*?^```", "", page_text(page), flags=re.M | re.S)


def anchors(page: Path) -> set[str]:
    return {slug(m.group(1)) for m in re.finditer(r"^#{1,6} (.+)$", prose(page), re.M)}


def test_every_relative_link_resolves():
    broken = []
    for page in PAGES:
        for target in re.findall(r"\]\(([^)\s]+)\)", prose(page)):
            if re.match(r"[a-z]+:", target):
                continue
            path, _, anchor = target.partition("#")
            dest = (page.parent / path).resolve() if path else page
            if not dest.exists():
                broken.append(f"{page.name}: {target}")
            elif anchor and (dest.suffix != ".md" or anchor not in anchors(dest)):
                broken.append(f"{page.name}: {target} (no such heading)")
    assert broken == []


#: paths the docs name that are made by the commands they show, not files of the checkout
MADE_BY_THE_EXAMPLES = ("generated/my_arm/", "generated/solo/")


def test_every_path_named_in_the_docs_exists():
    """Every repository path in backticks (tests/..., symdyn/..., docs/..., ...) is a file or folder."""
    missing = []
    for page in PAGES:
        for span in re.findall(r"`([^`\n]+)`", prose(page)):
            for word in span.split():
                word = word.rstrip(".,;:)")
                if not re.fullmatch(
                    r"(symdyn|tests|benchmarks|examples|templates|robots|generated|docs)/[\w./-]*", word
                ):
                    continue
                if not word.startswith(MADE_BY_THE_EXAMPLES) and not (ROOT / word).exists():
                    missing.append(f"{page.name}: {word}")
    assert missing == []


# -- README: the quickstart, the worked example and the tour ----------------------------------------


def test_quickstart_leaves_a_fresh_clone_clean(tmp_path):
    clone = fresh_clone(tmp_path)
    assert porcelain(clone) == ""
    derive = commands(QUICKSTART.text.split("&&")[-1])[0]
    done = run(derive, clone)
    assert done.returncode == 0, done.stderr
    assert "planar_2r_inverse_dynamics: 20 mul" in done.stdout and "planar_2r: optimize" in done.stderr
    assert porcelain(clone) == "", "the quickstart changed committed files"


@pytest.mark.slow
def test_quickstart_command_as_written_in_a_fresh_venv(tmp_path):
    """README command 1 exactly as written (a new .venv, pip install .), then the tour's check,
    simulate and latex with it."""
    clone = fresh_clone(tmp_path)
    done = subprocess.run(["bash", "-c", QUICKSTART.text], cwd=clone, capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, done.stderr[-3000:]
    assert porcelain(clone) == ""
    script = "".join(b.text for b in (TOUR_CHECK, TOUR_SIMULATE, TOUR_LATEX))
    done = subprocess.run(["bash", "-ec", script], cwd=clone, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "planar_2r: ok" in done.stdout and r"\tau_{1}" in done.stdout and "planar_2r: rk4" in done.stdout
    assert porcelain(clone) == "", "the tour changed the checkout"


def test_the_worked_example_is_the_shipped_robot():
    assert yaml.safe_load(WORKED_YAML.text) == yaml.safe_load((ROOT / "robots" / "planar_2r.yaml").read_text())


def test_the_worked_example_declarations_are_the_headers():
    header = (ROOT / "generated" / "planar_2r" / "planar_2r_dynamics.h").read_text()
    lines = WORKED_DECLARATIONS.text.splitlines()
    assert len(lines) == 2
    for line in lines:
        assert f"static inline {line}\n{{" in header, line


def test_the_worked_example_controller_compiles_and_reaches_its_goal(tmp_path):
    """YAML -> header (the quickstart's derive, here into a fresh folder) -> controller.c, built
    and run with the README's command, printing what the README shows."""
    from symdyn.verify.check import find_compiler

    needs(find_compiler(), "C compiler")
    derive = in_checkout(commands(QUICKSTART.text.split("&&")[-1])[0])
    done = run(derive, tmp_path)
    assert done.returncode == 0, done.stderr
    (tmp_path / "controller.c").write_text(WORKED_PROGRAM.text)
    assert WORKED_BUILD.text.startswith("cc ") and "controller.c" in WORKED_BUILD.text
    build = WORKED_BUILD.text.replace("cc ", f"{find_compiler()} ", 1)
    done = subprocess.run(["bash", "-ec", build], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout == WORKED_OUTPUT.text


# a backslash ending a line joins it to the next (no newline in the text)
SMALL_ARM = """<?xml version="1.0"?>
<robot name="acme_arm_description">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0 0 0.15"/><mass value="2"/>\
<inertia ixx="0.02" iyy="0.02" izz="0.004" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.12 0 0"/><mass value="1"/>\
<inertia ixx="0.002" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="flange"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.1"/>\
<axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="40"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>\
<origin xyz="0 0 0.3" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="2" effort="20"/></joint>
  <joint name="tool" type="fixed"><parent link="fore"/><child link="flange"/><origin xyz="0.25 0 0"/></joint>
</robot>
"""


def run_tour(block: Block, cwd: Path) -> subprocess.CompletedProcess:
    (step,) = commands(block.text)
    return run(in_checkout(step), cwd)


def test_the_tour_imports_a_urdf(tmp_path):
    (tmp_path / "my_arm.urdf").write_text(SMALL_ARM)
    done = run_tour(TOUR_IMPORT, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[0] == "wrote my_robots/my_arm.yaml"
    assert "  chain:    base -> flange, 2 dof (RR): shoulder, elbow" in done.stdout


@pytest.mark.slow  # (the default run stays within its 8 minutes; CI runs it)
def test_the_tour_checks_simulates_and_typesets_the_shipped_robot(tmp_path):
    """In another directory: the robot by its path."""
    check, sim, latex = (run_tour(b, tmp_path) for b in (TOUR_CHECK, TOUR_SIMULATE, TOUR_LATEX))
    for done in (check, sim, latex):
        assert done.returncode == 0, done.stderr
    assert "planar_2r: ok" in check.stdout
    assert re.search(
        r"planar_2r: rk4, dt = 0.001 s, 1001 samples over 1 s; energy -?[\d.e+-]+ J -> -?[\d.e+-]+ J", sim.stdout
    )
    assert r"\tau_{1}" in latex.stdout and r"\ddot{\theta}_{1}" in latex.stdout


def test_the_tour_grades_exercise_6_14(tmp_path):
    done = run_tour(TOUR_GRADE, tmp_path)
    assert done.returncode == 3, done.stderr
    assert done.stdout.splitlines() == EXERCISE_GRADED.text.splitlines()[1:]


def test_the_tour_writes_every_target(tmp_path):
    done = run_tour(TOUR_TARGETS, tmp_path)
    assert done.returncode == 0, done.stderr
    out = tmp_path / "build" / "rp_arm"
    for name in (
        "rp_arm_dynamics.h",
        "rp_arm_dynamics.py",
        "rp_arm_dynamics.hpp",
        "rp_arm_casadi.py",
        "rp_arm_dynamics.tex",
        "report.json",
        "matlab/rp_arm_mass_matrix.m",
    ):
        assert (out / name).is_file(), name


# -- docs/urdf.md ---------------------------------------------------------------------------------


def test_a_urdf_goes_to_a_header_named_as_the_docs_say(tmp_path):
    (tmp_path / "my_arm.urdf").write_text(SMALL_ARM)
    steps = commands(URDF_STEPS.text)
    assert all("robots/" not in w or "my_robots/" in w for step in steps for w in step)  # not into the shipped robots/
    assert [w[3] for w in steps] == ["import-urdf", "check", "derive"]
    outputs = []
    for words in steps:
        done = run(words, tmp_path)
        assert done.returncode == 0, (words, done.stderr)
        outputs.append(done)
    assert outputs[0].stdout.splitlines()[0] == "wrote my_robots/my_arm.yaml"
    assert "  chain:    base -> flange, 2 dof (RR): shoulder, elbow" in outputs[0].stdout
    assert "my_arm: ok" in outputs[1].stdout
    for name in ("my_arm_dynamics.h", "my_arm_dynamics.py", "report.json"):
        assert (tmp_path / "generated" / "my_arm" / name).is_file(), name
    assert "my_arm_inverse_dynamics(" in (tmp_path / "generated" / "my_arm" / "my_arm_dynamics.h").read_text()


def example_robot_data():
    from support import urdf_models as UM

    try:
        return UM.example_robot_data_dir()
    except (ImportError, FileNotFoundError, OSError):
        if os.environ.get("CI"):
            pytest.fail("example-robot-data is required in CI")
        pytest.skip("example-robot-data not installed (pip install '.[verify]')")


def test_the_import_summary_example_is_real_output(tmp_path):
    block = PANDA_SUMMARY.text.splitlines()
    words = commands(block[0])[0]
    from support import urdf_models as UM

    try:
        urdf = UM.example_robot_data_urdf("panda")
    except (ImportError, FileNotFoundError, OSError):
        if os.environ.get("CI"):
            pytest.fail("example-robot-data is required in CI")
        pytest.skip("example-robot-data not installed (pip install '.[verify]')")
    (tmp_path / "robots").mkdir()
    words = [str(urdf) if w == "panda.urdf" else w for w in words]
    done = run(words, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == block[1:]


def tree_steps(block: Block) -> list[list[str]]:
    """The commands of a block that uses $R, the folder its first line (or the tree block) sets."""
    text = block.text.replace("\\\n", " ")
    if text.startswith("R="):
        first, text = text.split("\n", 1)
        assert first.split()[0].endswith("cmeel.prefix/share/example-robot-data/robots")
    return commands(text.replace("$R", str(example_robot_data())))


@pytest.mark.slow
def test_the_tree_commands_run_and_print_what_the_docs_show(tmp_path):
    """ "A hand, a dual-arm robot": the --list, --tree imports, check and derive as written."""
    pytest.importorskip("pinocchio")
    steps = tree_steps(TREE_STEPS)
    assert [w[3] for w in steps] == ["import-urdf", "import-urdf", "import-urdf", "check", "derive"]
    done = [run(words, tmp_path, timeout=900) for words in steps]
    for words, d in zip(steps, done):
        assert d.returncode == 0, (words, d.stderr[-2000:])
    assert "joint_15.0: revolute q8" in done[0].stdout and "[leaf]" in done[0].stdout
    assert (tmp_path / "my_robots" / "allegro.yaml").is_file() and (tmp_path / "my_robots" / "baxter.yaml").is_file()
    assert "allegro: ok" in done[3].stdout
    header = (tmp_path / "generated" / "allegro" / "allegro_dynamics.h").read_text()
    assert (
        "allegro_frame_jacobian_link_3_0_tip(" in header
        and '#define ALLEGRO_JOINTS { "joint_0.0", "joint_1.0"' in header
    )
    # the summary shown: its command is the second step, its lines up to "..." the first lines printed
    shown = ALLEGRO_SUMMARY.text.splitlines()
    words = commands(shown[0])[0]
    assert words[:4] == steps[1][:4] and Path(steps[1][4]).name == words[4] and words[5:] == steps[1][5:]
    assert shown[-1] == "  ..."
    assert done[1].stdout.splitlines()[: len(shown) - 2] == shown[1:-1]


@pytest.mark.slow
def test_the_floating_base_commands_run(tmp_path):
    steps = tree_steps(FLOATING_STEPS)
    assert [w[3] for w in steps] == ["import-urdf", "derive"]
    for words in steps:
        done = run(words, tmp_path, timeout=900)
        assert done.returncode == 0, (words, done.stderr[-2000:])
    header = (tmp_path / "generated" / "solo" / "solo_dynamics.h").read_text()
    assert "#define SOLO_NQ 19" in header and "solo_centroidal_momentum_matrix(" in header


# -- docs/cli.md ----------------------------------------------------------------------------------


def test_the_validate_example_is_real_output():
    lines = VALIDATE_OUTPUT.text.splitlines()
    assert lines[0] == "$ symdyn validate robots/planar_3r.yaml"
    done = run(commands(lines[0])[0], ROOT)
    assert done.returncode == 0 and done.stdout.splitlines() == lines[1:]


def test_the_error_examples_are_real_output(tmp_path):
    """The three one-line errors under "Invalid input", made from planar_3r."""
    expected = VALIDATE_ERRORS.text.splitlines()
    base = yaml.safe_load((ROOT / "robots" / "planar_3r.yaml").read_text())
    edits = [
        lambda d: d["links"][2].__setitem__("inertia", {"ixx": [1, 2], "iyy": 1, "izz": 1}),
        lambda d: d["links"][0].__setitem__("masss", d["links"][0].pop("mass")),
        lambda d: d["links"][1].__setitem__("inertia", {"ixx": -1, "iyy": 1, "izz": 3}),
    ]
    (tmp_path / "robots").mkdir()
    got = []
    for edit in edits:
        doc = yaml.safe_load(yaml.safe_dump(base))
        edit(doc)
        (tmp_path / "robots" / "x.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
        done = run([sys.executable, "-m", "symdyn", "validate", "robots/x.yaml"], tmp_path)
        assert done.returncode == 1 and done.stdout == ""
        got.append(done.stderr.strip())
    assert got == expected


def click_commands():
    from symdyn.cli import cli

    return cli.commands


def options_of(command) -> set[str]:
    """The options `--help` shows (not the hidden, deprecated ones)."""
    return {
        opt
        for param in command.params
        if not getattr(param, "hidden", False)
        for opt in (*param.opts, *param.secondary_opts)
        if opt.startswith("-")
    }


def test_the_usage_lines_name_real_commands_and_options():
    """Every `symdyn COMMAND ...` line of a usage block names a command and only its options."""
    known = click_commands()
    checked = 0
    for block in USAGE_BLOCKS:
        text = re.sub(r"\n\s+", " ", block.text)  # continuation lines
        for line in text.splitlines():
            line = line.split("#")[0]
            words = line.split()
            assert words[0] == "symdyn" and words[1] in known, (block.where, line)
            used = set(re.findall(r"(?<![\w-])(--?[a-z][a-z0-9-]*)", " ".join(words[2:])))
            assert used <= options_of(known[words[1]]), (block.where, used - options_of(known[words[1]]))
            checked += 1
    assert checked >= 10


def test_the_cli_page_documents_every_command_and_option():
    text = page_text(CLI_PAGE)
    for name, command in click_commands().items():
        at = text.index(f"\n## {name}\n")
        section = text[at : text.find("\n## ", at + 1)]
        for opt in options_of(command) - {"-h", "--help"}:
            assert re.search(rf"`{re.escape(opt)}[` ]", section), f"{name} {opt}"


# -- docs/description.md --------------------------------------------------------------------------


def test_the_field_reference_names_every_field_of_the_schema():
    from symdyn.description import schema as K

    doc = yaml.safe_load(FIELDS.text)
    assert set(doc) == set(K.TOP_KEYS)
    link = doc["links"][0]
    assert set(link) <= set(K.LINK_KEYS) | set(K.URDF_LINK_KEYS)
    nested = {
        "base": (doc["base"], K.BASE_KEYS),
        "units": (doc["units"], K.UNITS_KEYS),
        "tool": (doc["tool"], K.TOOL_KEYS),
        "task": (doc["task"], K.TASK_KEYS),
        "frames": (doc["frames"][0], K.FRAME_KEYS),
        "origin": (doc["frames"][0]["origin"], K.ORIGIN_KEYS),
        "mimic": (link["mimic"], K.MIMIC_KEYS),
        "friction": (link["friction"], K.FRICTION_KEYS),
        "inertia": (link["inertia"], K.INERTIA_KEYS),
        "limits": (link["limits"], K.LIMIT_KEYS),
        "parameters": (doc["parameters"]["m1"], K.PARAMETER_KEYS),
    }
    for where, (got, keys) in nested.items():
        assert set(got) == set(keys), where
    # every key has a row of the reference tables or is named in the text
    text = prose(DESCRIPTION)
    every = {
        *K.TOP_KEYS,
        *K.LINK_KEYS,
        *K.URDF_LINK_KEYS,
        *K.BASE_KEYS,
        *K.FRAME_KEYS,
        *K.ORIGIN_KEYS,
        *K.MIMIC_KEYS,
        *K.FRICTION_KEYS,
        *K.INERTIA_KEYS,
        *K.LIMIT_KEYS,
        *K.TASK_KEYS,
        *K.PARAMETER_KEYS,
        *K.UNITS_KEYS,
        *K.PRIMITIVES,
        *K.CONVENTIONS,
        *K.JOINT_TYPES,
        *K.TASK_COMPONENTS,
    }
    missing = sorted(k for k in every if not re.search(rf"`[^`\n]*\b{re.escape(k)}\b[^`\n]*`", text))
    assert missing == []
    rows = {*K.TOP_KEYS, *K.LINK_KEYS, *K.URDF_LINK_KEYS}
    assert sorted(k for k in rows if not re.search(rf"^\| [^|]*`{re.escape(k)}`", text, re.M)) == []


@pytest.mark.parametrize("block", DESCRIPTION_EXAMPLES, ids=lambda b: b.where)
def test_the_description_examples_load(block):
    import symdyn

    robot = symdyn.load_robot(block.text)
    assert robot.warnings == ()


# -- docs/generated-code.md -----------------------------------------------------------------------


def test_the_regenerate_command_makes_what_is_committed():
    """The command regenerates exactly the files under generated/ (tests/codegen/test_generated.py
    compares their bytes with fresh derivations)."""
    files = {
        ".h": "{n}_dynamics.h",
        "python": "{n}_dynamics.py",
        "report": "report.json",
        "cpp": "{n}_dynamics.hpp",
        "casadi": "{n}_casadi.py",
        "matlab": "matlab/",
        "latex": "{n}_dynamics.tex",
    }
    names = {
        "c": ".h",
        "python": "python",
        "report": "report",
        "cpp": "cpp",
        "casadi": "casadi",
        "matlab": "matlab",
        "latex": "latex",
    }
    expected: dict[str, set[str]] = {}
    for words in commands(REGENERATE.text.replace("&&", "\n")):
        assert words[3] == "derive" and words[words.index("-o") + 1] == "generated"
        targets = words[words.index("--targets") + 1].split(",") if "--targets" in words else ["c", "python", "report"]
        paths = [p for w in words[4:] if w.startswith("robots/") for p in sorted(ROOT.glob(w))]
        assert paths
        for path in paths:
            name = yaml.safe_load(path.read_text())["name"]
            expected.setdefault(name, set()).update(files[names[t]].format(n=name) for t in targets)
    assert committed_outputs() == expected


def committed_outputs() -> dict[str, set[str]]:
    """{robot: its files under generated/ (a folder as "matlab/")}, for the shipped robots and any
    folder git tracks there, so that what the docs' own examples write (generated/my_arm/) does
    not count."""
    names = {yaml.safe_load(p.read_text())["name"] for p in (ROOT / "robots").glob("*.yaml")}
    if shutil.which("git") and (ROOT / ".git").exists():
        done = subprocess.run(["git", "ls-files", "generated"], cwd=ROOT, capture_output=True, text=True)
        names |= {Path(f).parts[1] for f in done.stdout.split()} if done.returncode == 0 else set()
    return {
        d.name: {p.name + ("/" if p.is_dir() else "") for p in d.iterdir()}
        for d in (ROOT / "generated").iterdir()
        if d.is_dir() and d.name in names
    }


def test_the_cpp_snippet_compiles(tmp_path):
    from symdyn.verify.check import find_compiler, find_eigen

    cxx, eigen = find_compiler(cxx=True), find_eigen()
    needs(cxx, "C++ compiler")
    needs(eigen, "Eigen")
    lines = CPP_SNIPPET.text.splitlines()
    includes = [line for line in lines if line.startswith("#include")]
    body = [line for line in lines if not line.startswith("#include")]
    program = "\n".join(
        [
            *includes,
            '#include "planar_2r_dynamics.hpp"',
            "int main() {",
            "Eigen::Matrix<double, 2, 1> q2 = Eigen::Matrix<double, 2, 1>::Zero(), qd2 = q2, tau2 = q2;",
            *body,
            "(void)M; (void)a; (void)b; (void)dtau_dq; (void)dtau_dqd;",
            "return 0;",
            "}",
            "",
        ]
    )
    (tmp_path / "snippet.cpp").write_text(program)
    done = run(
        [
            cxx,
            "-std=c++17",
            "-Wall",
            "-c",
            f"-I{eigen}",
            f"-I{ROOT / 'generated' / 'puma560'}",
            f"-I{ROOT / 'generated' / 'planar_2r'}",
            "snippet.cpp",
            "-o",
            "snippet.o",
        ],
        tmp_path,
    )
    assert done.returncode == 0, done.stderr[-3000:]


def test_the_casadi_snippet_runs():
    pytest.importorskip("casadi")
    sys.path.insert(0, str(ROOT / "generated" / "puma560"))
    try:
        scope: dict = {}
        exec(compile(CASADI_SNIPPET.text, CASADI_SNIPPET.where, "exec"), scope)
    finally:
        sys.path.remove(str(ROOT / "generated" / "puma560"))
    assert scope["A"].shape == (6, 12) and scope["tau"].shape == (6, 1)


# -- docs/grading.md ------------------------------------------------------------------------------


def test_the_exercise_file_is_the_shipped_one_and_its_grading_real_output():
    assert EXERCISE_FILE.text == (DOCS / "exercise_6_14.txt").read_text()
    lines = EXERCISE_GRADED.text.splitlines()
    assert lines[0] == "$ symdyn grade docs/exercise_6_14.txt"
    done = run(commands(lines[0])[0], ROOT)
    assert done.returncode == 3 and done.stdout.splitlines() == lines[1:]
    assert len(lines[1:]) == 10  # "the ten inconsistent terms and sums"


def test_the_homework_grading_is_real_output(tmp_path):
    (tmp_path / "hw.txt").write_text(HOMEWORK_FILE.text)
    lines = HOMEWORK_GRADED.text.splitlines()
    assert lines[0] == "$ symdyn grade hw.txt --robot robots/rp_arm.yaml"
    done = run(in_checkout(commands(lines[0])[0]), tmp_path)
    assert done.returncode == 3 and done.stdout.splitlines() == lines[1:], done.stderr


# -- docs/performance.md, docs/architecture.md --------------------------------------------------


def test_the_benchmark_commands_exist_with_their_options():
    import tomllib

    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    for words in commands(BENCHMARKS.text.replace("&&", "\n")):
        if words[:2] == [".venv/bin/pip", "install"]:
            extra = re.fullmatch(r"\.\[(\w+)\]", words[-1]).group(1)
            assert extra in extras
            continue
        assert words[0] == ".venv/bin/python" and (ROOT / words[1]).is_file(), words
        done = run([sys.executable, words[1], "--help"], ROOT, timeout=120)
        assert done.returncode == 0, done.stderr
        for opt in (w for w in words[2:] if w.startswith("--")):
            assert opt in done.stdout, (words[1], opt)


def test_the_pipeline_names_the_packages():
    first, second = PIPELINE.text.splitlines()
    stages = re.findall(r"[a-z]+", first)
    assert stages == ["description", "kinematics", "dynamics", "decompose", "optimize", "codegen", "latex", "verify"]
    for stage in stages:
        assert (ROOT / "symdyn" / stage).is_dir() or (ROOT / "symdyn" / f"{stage}.py").is_file(), stage
    assert "CLI" in second and (ROOT / "symdyn" / "cli.py").is_file()


# -- Python blocks everywhere ---------------------------------------------------------------------


def test_the_python_snippets_name_what_exists():
    """Every `symdyn.X`, `dyn.X`, `R.X`, `result.X`, `stepper.X`, `gen.X` and `report.X` the Python blocks use."""
    import numpy as np

    import symdyn

    text = "\n".join(b.text for b in PYTHON_BLOCKS)
    robot = symdyn.load_robot(ROOT / "robots" / "planar_2r.yaml")
    dyn = symdyn.derive(robot)
    result = symdyn.simulate(robot, [0.5, 0.0], None, None, t_end=0.01, dt=1e-3)
    from symdyn.codegen.emit import build
    from symdyn.verify.check import CheckResult

    objects = {
        "symdyn": symdyn,
        "dyn": dyn,
        "R": dyn.identification,
        "result": result,
        "stepper": symdyn.Stepper(robot, np.zeros(2), dt=1e-3, method="euler"),
        "gen": build(dyn, targets=(), functions=["gravity_terms"]),
        "report": CheckResult(equal_methods="", errors={}, compiler=None, ok=True),
    }
    used = {(who, name) for who, name in re.findall(r"\b(symdyn|dyn|R|result|stepper|gen|report)\.(\w+)", text)}
    assert len(used) > 30
    missing = sorted(f"{who}.{name}" for who, name in used if not hasattr(objects[who], name))
    assert missing == []
