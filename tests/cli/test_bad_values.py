"""Every flag of every command, with bad values derived from what it accepts: generated from
the parser, not listed by hand.

The parser is walked down to each command (``gesture``'s actions included); every argument
that takes a value gets the bad values of its kind (:mod:`mjhand.cli.values`: a number's
wrong type, empty, NaN, infinities, huge and out-of-range values; a missing file or a
folder for a file; an empty or wrongly suffixed output; an unknown name), the command's
other required arguments a good value. Each must exit 2 with one line naming the command
and the flag, no traceback and nothing written, and without reaching the work: the model
builders, the hand preparation and finger placement are replaced by a trap. A flag taking a
value without a type of :mod:`mjhand.cli.values` (nor choices) fails the test: a new flag
cannot slip past its checks.
"""

import argparse

import pytest

from mjhand.cli import build_parser
from mjhand.cli.values import Address, HandName, InputPath, Listed, Number, OutputPath
from tests.conftest import one_line, tree

# Flags whose values only the command knows (names in a file or a model): plain strings,
# refused by the handler before any model is built. Everything else declares a type.
CHECKED_BY_THE_COMMAND = {
    ("render", "--camera"),
    ("render", "--key"),
    ("gesture", "check", "names"),
    ("gesture", "render", "names"),
    ("gesture", "play", "sequence"),
}


def _commands(parser, words=()):
    """(words, [(parser, its words)] from the top down) for every command that runs."""
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield words
        return
    for name, sub in subs[0].choices.items():
        yield from _commands(sub, (*words, name))


def _levels(words):
    """The parsers from the top to the command ``words``, each with its words."""
    parser, levels = build_parser(), []
    for k in range(len(words) + 1):
        levels.append((parser, words[:k]))
        if k < len(words):
            sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
            parser = sub.choices[words[k]]
    return levels


def _valued(parser):
    """The arguments of ``parser`` that take a value (no flags, help or subcommands)."""
    return [
        a
        for a in parser._actions
        if not isinstance(a, argparse._SubParsersAction)
        and a.nargs != 0
        and not isinstance(a, argparse._HelpAction | argparse._VersionAction)
    ]


def _nargs(action) -> int:
    return action.nargs if isinstance(action.nargs, int) else 1


def _good(action) -> str:
    """A value ``action`` accepts (the place holds the files named here)."""
    kind = action.type
    if isinstance(kind, Number):
        middle = (kind.lo + kind.hi) / 2
        return str(round(middle)) if kind.integer else f"{middle:g}"
    if isinstance(kind, InputPath):
        return "afolder" if kind.folder else "afile.toml"
    if isinstance(kind, OutputPath):
        return "out" + (kind.suffixes[0] if kind.suffixes else "")
    if isinstance(kind, HandName):
        return kind.names[0]
    if isinstance(kind, Listed):
        return kind.names[0]
    if action.choices:
        return next(iter(action.choices))
    return "greeting"  # a sequence; a name the command checks


def _bad(action) -> dict[str, str]:
    """What is wrong -> a value ``action`` must refuse, from what it accepts."""
    kind = action.type
    if isinstance(kind, Number):
        bad = {
            "wrong type": "x",
            "empty": "",
            "NaN": "nan",
            "inf": "inf",
            "-inf": "-inf",
            "huge": "1" + "0" * 30 if kind.integer else "1e308",
            "below": _number(kind, kind.lo if kind.lo_open else kind.lo - 1),
            "above": _number(kind, kind.hi * 2 + 1),
        }
        if kind.lo >= 0:
            bad["negative"] = "-1"
        if kind.integer:
            bad["fraction"] = "1.5"
        return bad
    if isinstance(kind, InputPath):
        return {
            "empty": "",
            "missing": "no_such/file.toml",
            "wrong kind": "afile.toml" if kind.folder else "afolder",
        }
    if isinstance(kind, OutputPath):
        bad = {"empty": ""}
        if kind.suffixes:
            bad["wrong suffix"] = "out.txt"
        return bad
    if isinstance(kind, HandName):
        return {"unknown": "no_such_hand", "empty": "", "folder without hand.toml": "afolder"}
    if isinstance(kind, Listed | Address) or action.choices or kind is None:
        return {"unknown": "no_such_name", "empty": ""}
    raise AssertionError(f"{action.dest}: no bad values for type {kind!r}")


def _number(kind: Number, value: float) -> str:
    return str(int(value)) if kind.integer else f"{value:g}"


def _name(action) -> str:
    return action.option_strings[-1] if action.option_strings else action.dest


def _argv(words, bad: tuple, value) -> list[str]:
    """The command line of ``words`` with ``value`` for the argument ``bad`` (its level's
    words and its name), good values for the other required arguments."""
    argv = []
    for parser, level in _levels(words):
        argv += list(level[len(level) - 1 :]) if level else []
        for action in _valued(parser):
            if (*level, _name(action)) == bad:
                values = [value] + [_good(action)] * (_nargs(action) - 1)
            elif action.required or (not action.option_strings and action.nargs is None):
                values = [_good(action)] * _nargs(action)
            else:
                continue
            argv += [action.option_strings[-1], *values] if action.option_strings else values
    return argv


def _cases():
    cases = []
    for words in _commands(build_parser()):
        for parser, level in _levels(words):
            for action in _valued(parser):
                name = _name(action)
                typed = isinstance(action.type, Number | InputPath | OutputPath | Listed)
                typed = typed or isinstance(action.type, HandName | Address) or action.choices
                assert typed or (*level, name) in CHECKED_BY_THE_COMMAND, (words, name)
                for what, value in _bad(action).items():
                    argv = _argv(words, (*level, name), value)
                    label = f"{' '.join(words)} {name} {what}"
                    cases.append(pytest.param(level, name, argv, id=label))
    return cases


CASES = _cases()


def test_the_cases_cover_every_command():
    commands = [" ".join(words) for words in _commands(build_parser())]
    assert commands == [
        *("build", "render", "kapandji", "toi", "compare", "design", "place", "search"),
        *("thumb-axes", "grasp", "gesture list", "gesture check", "gesture render", "gesture play"),
    ]
    for command in commands:
        assert any(c.id.startswith(f"{command} ") for c in CASES), command
    assert len(CASES) > 300


@pytest.fixture(scope="module")
def place(tmp_path_factory):
    root = tmp_path_factory.mktemp("bad_values")
    (root / "afile.toml").write_text('name = "x"\n')
    (root / "afolder").mkdir()
    return root


@pytest.fixture()
def trapped(monkeypatch, place):
    """No bad value may reach the work: building a model, preparing a hand, placing."""
    import mjhand.hand
    import mjhand.model
    import mjhand.placement

    def trap(*args, **kwargs):
        raise AssertionError("a bad value reached the work")

    for module, name in (
        (mjhand.model, "build_model"),
        (mjhand.hand, "prepared"),
        (mjhand.placement, "place_fingers"),
    ):
        monkeypatch.setattr(module, name, trap)
    monkeypatch.chdir(place)
    return place


@pytest.mark.parametrize(("words", "flag", "argv"), CASES)
def test_a_bad_value_is_one_line_exit_2_naming_the_flag(trapped, capsys, words, flag, argv):
    """``words``: the command whose flag ``flag`` is (``mjhand gesture``'s own flags are
    refused by ``mjhand gesture``)."""
    from mjhand.cli import main

    before = tree(trapped)
    try:
        status = main(argv)
    except SystemExit as exit_:
        status = exit_.code
    err = capsys.readouterr().err
    assert status == 2, (argv, err)
    one_line(err)
    assert err.startswith(f"mjhand {' '.join(words)}: error: "), err
    assert not flag.startswith("-") or flag in err, err
    assert tree(trapped) == before
