"""The one-line refusal of a case file's text, shared by the tests of every case-file table."""
import pytest

from ifd.report.case import CaseError, parse_case


def case_refusal(text: str, where: str = "bad.toml") -> str:
    """The message with which :func:`ifd.report.case.parse_case` refuses ``text``, checked to be one line that
    starts by naming the file (the error contract of every user error)."""
    with pytest.raises(CaseError) as e:
        parse_case(text, where)
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith(f"{where}: "), msg
    return msg
