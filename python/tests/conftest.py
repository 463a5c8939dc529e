import os

import pytest

import needle_regrasp as nr

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def source(*parts):
    return os.path.join(SOURCE, *parts)


@pytest.fixture(scope="session")
def scene():
    return nr.scene_of(source("scenes", "dual_psm_needle.xml"))


@pytest.fixture(scope="session")
def paper():
    return nr.Problem.load(source("scenes", "problems", "paper_example.json"))


@pytest.fixture(scope="session")
def paper_plan(paper):
    return nr.plan(paper, seed=1)
