"""The ``mjhand`` parser: shared flags declared once as parents, in the order of the help."""

import argparse
import subprocess
import sys

import pytest

from mjhand.cli import COMMANDS, build_parser
from mjhand.cli.parsers import Parser, ik_options, sources


def _subparser(parser: argparse.ArgumentParser, name: str) -> argparse.ArgumentParser:
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return commands.choices[name]


def _flags(parser: argparse.ArgumentParser) -> list[str]:
    return [a.option_strings[-1] if a.option_strings else a.dest for a in parser._actions]


def test_every_command_in_help_order_with_a_handler():
    parser = build_parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert list(commands.choices) == [
        "build",
        "render",
        "kapandji",
        "toi",
        "compare",
        "design",
        "place",
        "search",
        "thumb-axes",
        "grasp",
        "gesture",
    ]
    assert len(COMMANDS) == len(commands.choices)
    for name, command in commands.choices.items():
        assert name == "gesture" or callable(command.get_default("run"))


def test_parents_keep_the_order_of_the_flags():
    parser = build_parser()
    assert _flags(_subparser(parser, "search")) == [
        "--help",
        "--spec",
        "--space",
        "--out",
        "--exact",
        "--tol",
        "--eps",
        "--seed",
        "--target",
        "--method",
        "--generations",
        "--population",
        "--workers",
        "--scheduler",
        "--fresh",
        "--json",
    ]
    assert _flags(_subparser(parser, "kapandji")) == [
        "--help",
        "--spec",
        "--model",
        "--hand",
        "--thumb-base",
        "--target",
        "--tol",
        "--eps",
        "--seed",
        "--json",
        "--render",
    ]


def test_sources_are_mutually_exclusive(tmp_path, capsys):
    parser = Parser(prog="p", parents=[sources("model", "spec", model_help="an MJCF file")])
    assert _flags(parser) == ["--help", "--model", "--spec"]
    for name in ("a.xml", "b.toml"):
        (tmp_path / name).write_text("x")
    with pytest.raises(SystemExit) as exit_:
        parser.parse_args(["--model", str(tmp_path / "a.xml"), "--spec", str(tmp_path / "b.toml")])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("p: error: argument --spec")
    with pytest.raises(ValueError):
        sources("spec", "camera")


def test_ik_options_defaults_and_range(capsys):
    parser = Parser(prog="p", parents=[ik_options()])
    args = parser.parse_args([])
    assert (args.tol, args.eps, args.seed) == (1.0, 0.5, 0)
    with pytest.raises(SystemExit) as exit_:
        parser.parse_args(["--tol", "0"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err == "p: error: argument --tol: 0: out of range; accepted: a number > 0 and <= 50 mm\n"


def test_help_imports_no_mujoco():
    code = (
        "import sys; from mjhand.cli import main\n"
        "try:\n    main(['search', '--help'])\nexcept SystemExit:\n    pass\n"
        "print(sorted(m for m in ('mujoco', 'numpy') if m in sys.modules))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.stdout.splitlines()[-1] == "[]"
