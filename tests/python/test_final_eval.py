"""benchmarks/final.py, the final evaluation's one command (issue 33 §4): its refusals, the plan's
parsing, the recommendation rule, the paired statistics, and that no rehearsal maps to a held-out
scene. Nothing here runs a simulation."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest
from conftest import REPO

sys.path.insert(0, str(REPO / "benchmarks"))
import final  # noqa: E402

PLAN_TEXT = (REPO / "docs" / "evaluation-plan.md").read_text(encoding="utf-8")


def plan_with(old: str, new: str) -> str:
    assert old in PLAN_TEXT, old
    return PLAN_TEXT.replace(old, new, 1)


def test_the_plan_parses_and_holds_what_section_5_needs() -> None:
    plan = final.parse_plan(PLAN_TEXT)
    roles = {f.role: f for f in plan.families if f.role}
    assert set(roles) == {"static", "walking", "ucy", "crowd"}
    for f in roles.values():  # §5 compares the recommended with every other planner there
        assert f.planners == plan.configurations
    crowd = next(f for f in plan.families if f.name == plan.targets["circle_contacts"]["family"])
    assert crowd.role == "crowd"
    assert (crowd.humans, crowd.setting, crowd.count()) == (5, "invisible", 500)
    assert plan.targets["circle_contacts"]["min_runs"] <= crowd.count()
    for f in plan.families:  # the recommended is one of the candidates: every family runs both
        assert set(plan.recommendation["candidates"]) <= set(f.planners)
    assert "People as people" in plan.changes


def test_the_plan_and_the_code_agree_on_the_swing_threshold() -> None:
    from atstar.sim.runner import SWING_OMEGA

    assert final.parse_plan(PLAN_TEXT).statistics["swing_omega"] == SWING_OMEGA


@pytest.mark.parametrize(("old", "new", "names"), [
    ("tuning: {budget: 16, scenes: 40}", "tuning: {budget: 16, scenes: 40}\nbudgt: 3", ("budgt", "3")),
    ("tuning: {budget: 16, scenes: 40}", "tuning: {budget: 1, scenes: 40}", ("tuning.budget", "1")),
    ("indices: [1000, 1499]", "indices: [1499, 1000]", ("families.circle5_invisible.indices", "[1499, 1000]")),
    ("file: crowds_zara03, planners: all", "file: crowds_zara03, planners: [atstar, astra]",
     ("families.zara03.planners", "astra")),
    ("kind: circle, humans: 5, setting: invisible", "kind: circle, humans: 5, setting: visible",
     ("families.circle5_invisible.setting", "'visible'")),
    ("\ncommit: ", "\ncommit: HEAD #", ("commit", "'HEAD'")),
    ("prefer: atstar,", "prefer: vfh,", ("recommendation.prefer", "'vfh'")),
    ("jerk: applied", "jerk: commanded", ("statistics.jerk", "'commanded'")),
    ("circle_indices: [0, 2]", "circle_indices: [1000, 1002]", ("rehearsal.circle_indices", "held out: 1000")),
    ("rehearsal: {indices: [0, 4]", "rehearsal: {indices: [198, 202]", ("rehearsal.indices", "held out: 200")),
    ("files: {crowds_zara03: crowds_zara02}", "files: {crowds_zara03: crowds_zara03}", ("rehearsal.files",)),
])
def test_a_bad_plan_is_one_error_naming_the_key_and_the_value(old: str, new: str, names: tuple[str, ...]) -> None:
    with pytest.raises(final.PlanError) as e:
        final.parse_plan(plan_with(old, new))
    for n in names:
        assert n in str(e.value)


def test_a_plan_needs_exactly_one_yaml_block() -> None:
    with pytest.raises(final.PlanError, match="one fenced yaml block, found 2"):
        final.parse_plan(PLAN_TEXT + "\n```yaml\ncommit: null\n```\n")


def test_the_final_run_is_refused_while_the_commit_is_unset(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    unset = re.sub(r"^commit: .*$", "commit: null", PLAN_TEXT, count=1, flags=re.M)
    (tmp_path / "plan.md").write_text(unset, encoding="utf-8")
    assert final.main(["--plan", str(tmp_path / "plan.md"), "--out", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()  # refused before anything is written
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "commit is unset" in err


def git(repo, *args: str) -> str:
    return subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=repo, check=True,
                          capture_output=True, text=True).stdout.strip()


@pytest.fixture
def repo(tmp_path):
    git(tmp_path, "init", "-q")
    (tmp_path / "docs").mkdir()
    (tmp_path / "code.py").write_text("x = 1\n")
    (tmp_path / "docs" / "evaluation-plan.md").write_text("plan\n")
    git(tmp_path, "add", ".")
    git(tmp_path, "commit", "-qm", "frozen")
    return tmp_path


def frozen(repo, commit: str | None) -> final.Plan:
    plan = final.parse_plan(PLAN_TEXT)
    return final.Plan(**{**plan.__dict__, "commit": commit})


def test_the_tree_checks(repo) -> None:
    head = git(repo, "rev-parse", "HEAD")
    assert "unset" in str(final.check_tree(frozen(repo, None), repo))
    assert final.check_tree(frozen(repo, head[:10]), repo) is None
    assert "not a commit" in str(final.check_tree(frozen(repo, "deadbeef12"), repo))
    (repo / "docs" / "results-final.md").write_text("results\n")  # the plan and results may follow it
    git(repo, "add", ".")
    git(repo, "commit", "-qm", "results")
    assert final.check_tree(frozen(repo, head), repo) is None
    (repo / "docs" / "results-final.md").write_text("more\n")  # uncommitted docs: still the same code
    assert final.check_tree(frozen(repo, head), repo) is None
    (repo / "docs" / "evaluation-plan.md").write_text("changed plan\n")  # but not the plan itself
    assert "dirty" in str(final.check_tree(frozen(repo, head), repo))
    git(repo, "checkout", "-q", "docs/evaluation-plan.md")
    (repo / "code.py").write_text("x = 2\n")
    assert "dirty" in str(final.check_tree(frozen(repo, head), repo))
    git(repo, "commit", "-qam", "changed code")
    why = str(final.check_tree(frozen(repo, head), repo))
    assert "differs from the plan's commit" in why and "\n" not in why


def winner(score: float, qualifies: bool = True) -> dict:
    return {"params": {}, "score": score, "qualifies": qualifies}


RULE = {"candidates": ("atstar", "atstar_history"), "prefer": "atstar", "tie_score_deg": 0.5}


@pytest.mark.parametrize(("a", "h", "expected"), [
    (winner(24.6), winner(25.3), "atstar"),  # the lower score
    (winner(25.3), winner(24.9), "atstar"),  # the history cost lower by 0.4 only: a tie, the simpler one
    (winner(25.3), winner(24.7), "atstar_history"),  # lower by 0.6
    (winner(20.0, qualifies=False), winner(30.0), "atstar_history"),  # only the qualifying ones
    (winner(20.0, qualifies=False), None, "atstar"),  # none qualifies: the preferred, flagged
])
def test_the_recommendation_rule(a, h, expected) -> None:
    rec, why = final.recommend({"atstar": a, "atstar_history": h}, RULE)
    assert rec == expected and why


def rows(config: str, values: list[float | None], metric: str = "omega_swings") -> list[dict]:
    return [{"config": config, "scenario": f"s-{i}", "seed": i, metric: v} for i, v in enumerate(values)]


def test_paired_differences_by_hand() -> None:
    rs = rows("atstar", [1.0, 2.0, 3.0, 4.0]) + rows("astar", [2.0, 3.0, 3.2, 6.0])
    s = final.paired(rs, "atstar", "astar", "omega_swings", 0.5)
    assert s is not None
    # d = -1, -1, -0.2, -2: mean -1.05, sd 0.7371, t(3) = 3.182446 -> half-width 1.1729
    assert s["n"] == 4 and s["mean"] == pytest.approx(-1.05)
    assert s["hi"] - s["mean"] == pytest.approx(3.182446 * 0.737111 / 2, rel=1e-5)
    assert (s["wins"], s["ties"], s["losses"]) == (3, 1, 0)
    assert s["verdict"] == "tie"  # the interval [-2.22, +0.12] holds zero
    far = final.paired(rows("atstar", [1.0, 1.1, 0.9, 1.0]) + rows("astar", [3.0, 3.0, 3.1, 2.9]),
                       "atstar", "astar", "omega_swings", 0.5)
    assert far is not None and far["verdict"] == "below" and far["wins"] == 4
    # a scene the other configuration did not run, or a metric undefined in one, is left out
    part = final.paired(rows("atstar", [1.0, 2.0, None]) + rows("astar", [2.0, 2.0, 5.0])[:3], "atstar", "astar",
                        "omega_swings", 0.0)
    assert part is not None and part["n"] == 2 and (part["wins"], part["ties"]) == (1, 1)
    assert final.paired(rows("atstar", [1.0]) + rows("astar", [2.0]), "atstar", "astar", "omega_swings", 0) is None


def test_no_rehearsal_maps_to_a_held_out_scene() -> None:
    plan = final.parse_plan(PLAN_TEXT)
    for f in plan.families:
        dev = final.rehearsal_tasks(f, plan.rehearsal)
        assert dev and not any(final.is_held_out(t) for t in dev), f.name
        assert all(final.is_held_out(t) for t in final.family_tasks(f)), f.name  # the final run's are held out
        if f.kind in ("pedestrians", "mixed"):
            assert all("zara03" not in str(t["path"]) for t in dev)


def test_a_held_out_scene_is_refused_outside_the_final_run() -> None:
    plan = final.parse_plan(PLAN_TEXT)
    task = final.family_tasks(plan.families[0])[0]
    with pytest.raises(RuntimeError, match="held-out"):
        final.run_task((task, "astar", "astar", {}, False, False))


def test_a_rerun_on_the_same_commit_keeps_both(tmp_path) -> None:
    page = tmp_path / "results-final.md"
    final.add_to_results("# Final evaluation: commit abc1234\n\nfirst\n", "abc1234", page)
    final.add_to_results("# Final evaluation: commit abc1234\n\nsecond\n", "abc1234", page)
    text = page.read_text()
    assert "first" in text and "second" in text
    assert len(re.findall(r"^<!-- final run \d+ on abc1234 -->", text, flags=re.M)) == 2
    assert "re-run on the same commit abc1234: run 2" in text


def test_a_rerun_gets_its_own_folder_and_an_unfinished_one_is_resumed(tmp_path) -> None:
    assert final.run_folder(tmp_path, "abc1234") == tmp_path / "abc1234"
    (tmp_path / "abc1234").mkdir()
    (tmp_path / "abc1234" / "static.csv").write_text("")  # unfinished: resumed
    assert final.run_folder(tmp_path, "abc1234") == tmp_path / "abc1234"
    (tmp_path / "abc1234" / "report.md").write_text("done")
    assert final.run_folder(tmp_path, "abc1234") == tmp_path / "abc1234-run2"


def test_a_resumed_family_keeps_its_whole_rows_and_drops_a_half_written_one(tmp_path) -> None:
    path = tmp_path / "static.csv"
    row = {k: "1" for k in final.COLUMNS}
    lines = [",".join(final.COLUMNS)]
    for i in range(2):
        lines.append(",".join({**row, "scenario": f"static-{i}", "seed": str(i), "config": "astar",
                               "success": "True", "timeout": "False"}[k] for k in final.COLUMNS))
    lines.append("static-2,2,astar")  # the run that was being written when the sweep stopped
    path.write_text("\n".join(lines) + "\n")
    jobs = [({"scenario": f"static-{i}", "seed": i}, "astar", "astar", {}, False, False) for i in range(2)]
    said: list[str] = []
    rows = final.run_family(jobs, path, 1, said.append)  # both done: nothing runs
    assert [r["scenario"] for r in rows] == ["static-0", "static-1"]
    assert path.read_text().count("\n") == 3 and "resumed, 2 runs" in said[0]
