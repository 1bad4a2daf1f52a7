"""The compiled analyser (mypyc, see setup.py) and the plain Python one agree, and a
stale build is never run."""

from __future__ import annotations

from vcm_core.testing import CompiledContract


class TestCompiledAnalyser(CompiledContract):
    package = "vcm_emotion"
    stale_module = "analyser"
    probe = """
        from vcm_emotion.analyser import Analyser
        a = Analyser()
        result = [a.analyse(t) for t in data]
    """
    probe_input = [
        "I'm so happy to see you again!!! :-)",
        "Well , I don ’ t think so . I hate going . It always hurts .",
        "Are you serious? That's a nasty infection you have. WOW, I'M THRILLED.",
        "Mr. Smith is 3.5 m tall... really? I'd be very very sorry if he left, but I'm glad",
        "rock'n'roll isn't dead, students' papers: 90's music, don't.",
        "Ünïcödé — naïve café; Kelvin \u212a and İstanbul!? e.g. www.example.com. Done",
        "How are you ? I am A - OK , thanks — at 10:30 : ) İ ’ s fine ... ok",
    ]
