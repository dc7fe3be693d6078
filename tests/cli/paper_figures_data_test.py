"""The paper's digitized points compiled into the client (client/paper_figure_4a.hpp,
client/paper_figure_4b.hpp) are the points of tests/data/ristow1997/, value for value: the
figures and the like-with-like f_c read one set of numbers.
    python3 -m pytest -c tests/pytest.ini tests/cli/paper_figures_data_test.py"""
import csv
import os
import re

import pytest

TOP = os.path.join(os.path.dirname(__file__), "..", "..")


def header_points(header, array):
    text = open(os.path.join(TOP, "client", header)).read()
    body = re.search(array + r"\[\] = \{(.*?)\};", text, re.S)
    assert body, f"{array} not in {header}"
    return [(float(f), float(v)) for f, v in re.findall(r"\{([-\d.e+]+), ([-\d.e+]+)\}", body.group(1))]


def csv_points(name):
    with open(os.path.join(TOP, "tests", "data", "ristow1997", name)) as f:
        rows = list(csv.reader(f))[1:]
    return [(float(a), float(b)) for a, b in rows]


@pytest.mark.parametrize("header,array,name", [
    ("paper_figure_4a.hpp", "kPaperFig4aEkin3cm", "fig4a_Ekin_vs_f_A0_3cm.csv"),
    ("paper_figure_4a.hpp", "kPaperFig4aEkin7cm", "fig4a_Ekin_vs_f_A0_7cm.csv"),
    ("paper_figure_4b.hpp", "kPaperFig4bTgran3cm", "fig4b_Tgran_vs_f_A0_3cm.csv"),
    ("paper_figure_4b.hpp", "kPaperFig4bTgran7cm", "fig4b_Tgran_vs_f_A0_7cm.csv"),
])
def test_compiled_points_are_the_digitized_csv(header, array, name):
    compiled, digitized = header_points(header, array), csv_points(name)
    assert len(compiled) == len(digitized) > 10
    assert compiled == digitized
