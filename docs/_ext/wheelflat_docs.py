"""The site's own Sphinx extension: commands that run as they are written, and tables made from the registries.

``wheelflat-commands``
    A block of shell lines, each ``wheelflat ...``, run at build time by this Python (``python -m wheelflat``) in the
    page's own folder, ``docs/_work/pages/<page>`` (emptied when the page is read afresh), shown as written with
    what each printed. A command that fails fails the build, unless the block says ``:exit: N`` (the error a page
    shows on purpose). Files the commands write stay there, so that a page can show their figures
    (``/_work/pages/<page>/NAME.png``).

``wheelflat-python``
    A Python script run in the same folder, shown with what it printed; one that fails fails the build.

Generated pages
    At every build ``docs/_work/generated/`` gets the tables of parameters, metrics and presets, made from
    ``wheelflat.params.registry``, ``wheelflat.model.metrics`` and ``wheelflat.params.presets``, the command line's
    reference, made from its parser, and the list of tests by kind of evidence, made from ``tests/``: the pages
    include them, so they cannot drift from the code.

The docstrings' entries
    wheelflat's numpydoc sections write ``name : what it is [unit]`` (the types are in the signatures);
    :func:`descriptions_not_types` hands them to numpydoc as descriptions.
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.application import Sphinx
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective

HERE = Path(__file__).resolve().parents[1]
WORK = HERE / "_work"
PAGES = WORK / "pages"
GENERATED = WORK / "generated"

logger = logging.getLogger(__name__)

#: one command may take this long [s] before the build says it hangs
COMMAND_TIMEOUT_S = 300


def _commands(lines: list[str]) -> list[str]:
    """The block's commands, a trailing backslash joining a line to the next."""
    out: list[str] = []
    pending = ""
    for line in lines:
        if not line.strip() and not pending:
            continue
        text = line.rstrip()
        if text.endswith("\\"):
            pending += text[:-1].rstrip() + " "
            continue
        out.append((pending + text.strip()).strip())
        pending = ""
    if pending:
        out.append(pending.strip())
    return out


def page_folder(directive: SphinxDirective) -> Path:
    """The folder a page's commands run in, ``docs/_work/pages/<page>``: emptied when the page is read afresh, so
    that every build runs its commands as a reader would, in a folder of their own."""
    folder = PAGES / directive.env.docname
    if not directive.env.temp_data.get("wheelflat_folder"):
        shutil.rmtree(folder, ignore_errors=True)
        directive.env.temp_data["wheelflat_folder"] = True
    folder.mkdir(parents=True, exist_ok=True)
    return folder


class WheelflatCommands(SphinxDirective):
    """Run the block's ``wheelflat`` commands and show each with its output."""

    has_content = True
    option_spec = {"exit": directives.nonnegative_int, "hide-output": directives.flag, "env": directives.unchanged}

    def run(self) -> list[nodes.Node]:
        folder = page_folder(self)
        want = self.options.get("exit", 0)
        env = dict(os.environ, COLUMNS="110", NO_COLOR="1", PYTHONWARNINGS="ignore::DeprecationWarning")
        for pair in (self.options.get("env") or "").split():
            key, _, value = pair.partition("=")
            env[key] = value
        shown: list[str] = []
        for command in _commands(list(self.content)):
            argv = shlex.split(command)
            if not argv or argv[0] != "wheelflat":
                raise self.error(f"wheelflat-commands: {command!r} is not a wheelflat command")
            start = time.perf_counter()
            try:
                proc = subprocess.run([sys.executable, "-m", "wheelflat", *argv[1:]], cwd=folder, env=env,
                                      capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)  # fmt: skip
            except subprocess.TimeoutExpired as e:
                raise self.error(f"{command!r} ran past {COMMAND_TIMEOUT_S} s") from e
            logger.info(f"[wheelflat-commands] {command} ({time.perf_counter() - start:.1f} s)")
            if proc.returncode != want:
                raise self.error(
                    f"{command!r} exited {proc.returncode} (the page expects {want}):\n{proc.stdout}{proc.stderr}"
                )
            shown.append(f"$ {command}")
            output = (proc.stdout + proc.stderr).rstrip()
            if output and "hide-output" not in self.options:
                shown.append(output)
        block = nodes.literal_block("\n".join(shown), "\n".join(shown))
        block["language"] = "console"
        return [block]


class WheelflatPython(SphinxDirective):
    """Run the block as a Python script in the tutorial's folder; show it, and what it printed."""

    has_content = True

    def run(self) -> list[nodes.Node]:
        folder = page_folder(self)
        code = "\n".join(self.content)
        env = dict(os.environ, MPLBACKEND="Agg", PYTHONWARNINGS="ignore::DeprecationWarning")
        start = time.perf_counter()
        try:
            proc = subprocess.run([sys.executable, "-c", code], cwd=folder, env=env, capture_output=True,
                                  text=True, timeout=COMMAND_TIMEOUT_S)  # fmt: skip
        except subprocess.TimeoutExpired as e:
            raise self.error(f"the Python block ran past {COMMAND_TIMEOUT_S} s") from e
        logger.info(f"[wheelflat-python] {self.env.docname} ({time.perf_counter() - start:.1f} s)")
        if proc.returncode != 0:
            raise self.error(f"the Python block failed:\n{proc.stdout}{proc.stderr}")
        source = nodes.literal_block(code, code)
        source["language"] = "python"
        out = [source]
        if proc.stdout.strip():
            printed = proc.stdout.rstrip()
            block = nodes.literal_block(printed, printed)
            block["language"] = "text"
            out.append(block)
        return out


def presets_table() -> str:
    """Every wagon and track preset with each value, its unit and the preset's source."""
    from wheelflat.params import presets
    from wheelflat.params.registry import PARAMETERS

    lines: list[str] = []
    for group, table in (("wagon", presets.WAGONS), ("track", presets.TRACKS)):
        for name, factory in table.items():
            obj = factory()
            lines += [f"## `{name}`", "", f"{obj.name}. Source: {obj.source}", "",
                      "| parameter | symbol | value | unit | meaning |", "|---|---|---|---|---|"]  # fmt: skip
            for key, value in obj.to_dict().items():
                if key in ("name", "source"):
                    continue
                if isinstance(value, str):  # a law or a beam theory: a choice, not a number
                    lines.append(f"| `{group}.{key}` | | {value} | | the choice of {key.replace('_', ' ')} |")
                    continue
                p = PARAMETERS[f"{group}.{key}"]
                lines.append(f"| `{group}.{key}` | {p.alias} | {value:g} | {p.unit} | {p.meaning} |")
            lines.append("")
    return "\n".join(lines)


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def cli_reference() -> str:
    """Every command of the command line with its usage, its help and each option's help (its unit in brackets
    and its default), as the parser itself prints them."""
    import typer

    from wheelflat.cli.entry import app  # importing the entry registers every command

    root = typer.main.get_command(app)
    root_ctx = typer.Context(root, info_name="wheelflat")
    lines: list[str] = []
    for name in sorted(root.commands):  # type: ignore[attr-defined]
        command = root.commands[name]  # type: ignore[attr-defined]
        ctx = typer.Context(command, info_name=name, parent=root_ctx)
        lines += [f"## `wheelflat {name}`", "", (command.help or "").strip(), "", "```text",
                  command.get_usage(ctx).strip(), "```", ""]  # fmt: skip
        rows = []
        for param in command.params:
            if getattr(param, "hidden", False):
                continue
            record = param.get_help_record(ctx)
            if record is None:  # an argument: its name and the command's help describe it
                rows.append((param.human_readable_name.upper(), "argument"))
                continue
            rows.append(record)
        if rows:
            lines += ["| option | meaning [unit], default |", "|---|---|"]
            lines += [f"| `{_cell(opt)}` | {_cell(text)} |" for opt, text in rows]
        else:
            lines.append("No options but `--help`.")
        lines.append("")
    return "\n".join(lines)


#: the test folders that hold evidence, in the order the validation page gives them, with what each kind is
EVIDENCE = {
    "closed_form": "closed forms and limiting cases",
    "balance": "balance laws",
    "convergence": "convergence rates",
    "published": "published numbers",
    "fast": "the fast solver against the reference and against independent results",
}


def tests_table() -> str:
    """Every test module of the evidence folders with the first sentence of its docstring and its tests' names."""
    import ast

    root = HERE.parent / "tests"
    lines: list[str] = []
    for folder, kind in EVIDENCE.items():
        lines += [f"### {kind} (`tests/{folder}`)", ""]
        for path in sorted((root / folder).glob("test_*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            doc = (ast.get_docstring(tree) or "").strip().split("\n\n")[0]
            names = [n.name[5:].replace("_", " ") for n in tree.body
                     if isinstance(n, ast.FunctionDef) and n.name.startswith("test_")]  # fmt: skip
            lines.append(f"`{path.name}`: {' '.join(doc.split())}")
            lines.append("")
            lines += [f"- {name}" for name in names]
            lines.append("")
    return "\n".join(lines)


def write_generated(app: Sphinx) -> None:
    from wheelflat.model import metrics
    from wheelflat.params import registry

    GENERATED.mkdir(parents=True, exist_ok=True)
    tables = {"parameters.md": registry.markdown_table(), "metrics.md": metrics.markdown_table(),
              "presets.md": presets_table(), "cli.md": cli_reference(),
              "tests.md": tests_table()}  # fmt: skip
    for name, text in tables.items():
        path = GENERATED / name
        if not path.exists() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")


#: numpydoc's sections whose entries are ``name : type``; wheelflat's docstrings write ``name : what it is [unit]``
#: there (the types are in the signatures), which numpydoc would set as a type
ENTRY_SECTIONS = ("Parameters", "Attributes", "Other Parameters", "Yields", "Receives", "Raises", "Warns")


def descriptions_not_types(app: Sphinx, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    """Rewrite each entry ``name : text`` of the entry sections as ``name`` with ``text`` as its description, so
    that numpydoc shows what the project's docstrings mean (before numpydoc reads them)."""
    section = None
    base = None
    out: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        stripped = line.strip()
        if i + 1 < len(lines) and set(lines[i + 1].strip()) == {"-"} and stripped:
            section = stripped if stripped in ENTRY_SECTIONS else None
            base = len(line) - len(line.lstrip())
            out += [line, lines[i + 1]]
            i += 2
            continue
        indent = len(line) - len(line.lstrip())
        if section and stripped and indent == base and " : " in stripped and not stripped.startswith(("*", "-")):
            entry, _, text = stripped.partition(" : ")
            out.append(" " * indent + entry)
            out.append(" " * (indent + 4) + text)
        else:
            out.append(line)
        i += 1
    lines[:] = out


def setup(app: Sphinx) -> dict[str, Any]:
    app.connect("autodoc-process-docstring", descriptions_not_types, priority=100)
    app.add_directive("wheelflat-commands", WheelflatCommands)
    app.add_directive("wheelflat-python", WheelflatPython)
    app.connect("builder-inited", write_generated)
    return {"version": "1", "parallel_read_safe": False, "parallel_write_safe": True}
