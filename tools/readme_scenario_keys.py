"""Rewrite the scenario-key tables of docs/scenarios.md from atstar.sim.schema (between the two marker lines).

    python tools/readme_scenario_keys.py
"""

from __future__ import annotations

from pathlib import Path

from atstar.sim.schema import key_table

BEGIN = "<!-- scenario keys: made by tools/readme_scenario_keys.py from atstar.sim.schema -->"
END = "<!-- end of scenario keys -->"


def main() -> None:
    page = Path(__file__).resolve().parents[1] / "docs" / "scenarios.md"
    text = page.read_text()
    head, _, rest = text.partition(BEGIN)
    _, _, tail = rest.partition(END)
    page.write_text(f"{head}{BEGIN}\n\n{key_table()}\n{END}{tail}")


if __name__ == "__main__":
    main()
