"""python -m virbot_tui.export_bench measures programs that virbot plans."""

from __future__ import annotations


def test_the_export_bench_s_programs_at_its_default_size_are_ones_virbot_plans():
    from virbot_tui.core.language import MAX_STATEMENTS
    from virbot_tui.export_bench import programs

    sizes = [text.count(";") for text in programs(100_000).values()]
    assert sizes == [100_000, MAX_STATEMENTS]
