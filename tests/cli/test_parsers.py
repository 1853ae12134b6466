"""The ``mjhand`` parser: shared flags declared once as parents, in the order of the help."""

import argparse
import subprocess
import sys

import pytest

from mjhand.cli import COMMANDS, build_parser
from mjhand.cli.common import check_tolerances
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


def test_sources_are_mutually_exclusive(capsys):
    parser = Parser(prog="p", parents=[sources("model", "spec", model_help="an MJCF file")])
    assert _flags(parser) == ["--help", "--model", "--spec"]
    with pytest.raises(SystemExit) as exit_:
        parser.parse_args(["--model", "a.xml", "--spec", "b.toml"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("p: error: argument --spec")
    with pytest.raises(ValueError):
        sources("spec", "camera")


def test_ik_options_defaults_and_range():
    args = Parser(parents=[ik_options()]).parse_args([])
    assert (args.tol, args.eps, args.seed) == (1.0, 0.5, 0)
    check_tolerances(args)
    from mjhand.errors import MjhandError

    with pytest.raises(MjhandError, match=r"--tol 0\.0"):
        check_tolerances(argparse.Namespace(tol=0.0, eps=0.5))


def test_help_imports_no_mujoco():
    code = (
        "import sys; from mjhand.cli import main\n"
        "try:\n    main(['search', '--help'])\nexcept SystemExit:\n    pass\n"
        "print(sorted(m for m in ('mujoco', 'numpy') if m in sys.modules))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.stdout.splitlines()[-1] == "[]"
