"""Build ``src/vcm_emotion/data/emoji.tsv``: the emoji the analyser reads, with their
emotion, intensity and ambiguity.

    .venv/bin/python plugins/emotion/scripts/build_emoji.py   (needs: pip install emoji)

The emoji themselves, and every variant of each, come from the ``emoji`` package
(PyPI; BSD licence; its data follows the Unicode CLDR short names): for each CLDR
name below, every fully-qualified emoji whose name is that name (or that name with a
skin tone) is written, in the base form the analyser looks up (without variation
selectors or skin-tone modifiers). The emotion of each name is this project's own
reading, after the Emoji Sentiment Ranking (Kralj Novak et al., 2015) for which way
each leans; ``ambiguous`` marks those whose use is mixed (😂 for laughter and for
despair, 🙂 for warmth and for coldness, 🙃 for irony): they decide only a sentence
whose words say nothing.
"""

from __future__ import annotations

import sys
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "src" / "vcm_emotion" / "data" / "emoji.tsv"

#: CLDR name -> (category, intensity 1-3, ambiguous)
NAMES: dict[str, tuple[str, int, bool]] = {
    # happy
    "grinning_face": ("happy", 2, False), "grinning_face_with_big_eyes": ("happy", 2, False),
    "grinning_face_with_smiling_eyes": ("happy", 3, False), "beaming_face_with_smiling_eyes": ("happy", 3, False),
    "grinning_squinting_face": ("happy", 3, False), "rolling_on_the_floor_laughing": ("happy", 3, False),
    "smiling_face_with_smiling_eyes": ("happy", 2, False), "smiling_face_with_heart-eyes": ("happy", 3, False),
    "smiling_face_with_hearts": ("happy", 3, False), "star-struck": ("happy", 3, False),
    "face_blowing_a_kiss": ("happy", 2, False), "kissing_face_with_closed_eyes": ("happy", 2, False),
    "kissing_face_with_smiling_eyes": ("happy", 2, False), "smiling_face": ("happy", 2, False),
    "smiling_face_with_halo": ("happy", 2, False), "relieved_face": ("happy", 1, False),
    "face_savoring_food": ("happy", 2, False), "partying_face": ("happy", 3, False),
    "smiling_face_with_open_hands": ("happy", 2, False), "winking_face": ("happy", 1, False),
    "smiling_face_with_tear": ("happy", 1, True), "face_holding_back_tears": ("happy", 1, True),
    "slightly_smiling_face": ("happy", 1, True), "upside-down_face": ("happy", 1, True),
    "face_with_tears_of_joy": ("happy", 3, True), "grinning_face_with_sweat": ("happy", 1, True),
    "smirking_face": ("happy", 1, True), "face_with_tongue": ("happy", 1, False),
    "winking_face_with_tongue": ("happy", 2, False), "squinting_face_with_tongue": ("happy", 2, False),
    "grinning_cat": ("happy", 2, False), "grinning_cat_with_smiling_eyes": ("happy", 3, False),
    "cat_with_tears_of_joy": ("happy", 3, True), "smiling_cat_with_heart-eyes": ("happy", 3, False),
    "red_heart": ("happy", 3, False), "sparkling_heart": ("happy", 3, False), "growing_heart": ("happy", 3, False),
    "two_hearts": ("happy", 3, False), "revolving_hearts": ("happy", 3, False),
    "heart_with_ribbon": ("happy", 2, False),
    "orange_heart": ("happy", 2, False), "yellow_heart": ("happy", 2, False), "green_heart": ("happy", 2, False),
    "blue_heart": ("happy", 2, False), "purple_heart": ("happy", 2, False), "heart_exclamation": ("happy", 2, False),
    "party_popper": ("happy", 2, False), "confetti_ball": ("happy", 2, False), "clapping_hands": ("happy", 1, True),
    "thumbs_up": ("happy", 1, True), "raising_hands": ("happy", 2, False),
    # sad
    "crying_face": ("sad", 2, False), "loudly_crying_face": ("sad", 3, False), "pensive_face": ("sad", 2, False),
    "disappointed_face": ("sad", 2, False), "worried_face": ("sad", 1, True),
    "sad_but_relieved_face": ("sad", 1, False),
    "weary_face": ("sad", 2, True), "tired_face": ("sad", 2, True), "persevering_face": ("sad", 2, False),
    "confounded_face": ("sad", 2, False), "frowning_face": ("sad", 2, False),
    "slightly_frowning_face": ("sad", 1, False), "pleading_face": ("sad", 1, True),
    "downcast_face_with_sweat": ("sad", 2, False), "crying_cat": ("sad", 2, False), "broken_heart": ("sad", 3, False),
    "face_exhaling": ("sad", 1, True),
    # anger
    "angry_face": ("anger", 2, False), "enraged_face": ("anger", 3, False), "pouting_cat": ("anger", 2, False),
    "face_with_symbols_on_mouth": ("anger", 3, False), "angry_face_with_horns": ("anger", 3, False),
    "face_with_steam_from_nose": ("anger", 2, True), "anger_symbol": ("anger", 2, False),
    "unamused_face": ("anger", 1, True), "face_with_rolling_eyes": ("anger", 1, True),
    # fear
    "fearful_face": ("fear", 2, False), "face_screaming_in_fear": ("fear", 3, False),
    "anxious_face_with_sweat": ("fear", 2, False), "anguished_face": ("fear", 2, False),
    "grimacing_face": ("fear", 1, True), "weary_cat": ("fear", 2, False), "face_with_peeking_eye": ("fear", 1, True),
    # disgust
    "nauseated_face": ("disgust", 2, False), "face_vomiting": ("disgust", 3, False),
    "face_with_medical_mask": ("disgust", 1, True),
    # surprise
    "astonished_face": ("surprise", 3, False), "face_with_open_mouth": ("surprise", 2, False),
    "hushed_face": ("surprise", 2, False), "exploding_head": ("surprise", 3, False),
    "flushed_face": ("surprise", 2, True), "frowning_face_with_open_mouth": ("surprise", 2, False),
    "face_with_open_eyes_and_hand_over_mouth": ("surprise", 2, False),
    "face_with_hand_over_mouth": ("surprise", 1, True),
}

def base(e: str) -> str:
    """``e`` in the form the analyser looks emoji up in (vcm_emotion.text drops the same characters)."""
    from vcm_emotion.text import EMOJI_DROPPED

    return "".join(c for c in e if c not in EMOJI_DROPPED)


def build() -> list[tuple[str, str, str, int, bool]]:
    import emoji

    by_name: dict[str, list[str]] = {}
    for e, data in emoji.EMOJI_DATA.items():
        name = data["en"].strip(":")
        stem = name.split("_skin_tone")[0].rsplit("_", 1)[0] if "_skin_tone" in name else name
        for key in {name, stem}:
            by_name.setdefault(key, []).append(e)
    rows: dict[str, tuple[str, str, str, int, bool]] = {}
    missing = [n for n in NAMES if n not in by_name]
    if missing:
        raise SystemExit(f"names not in emoji {emoji.__version__}: {', '.join(missing)}")
    for name, (category, intensity, ambiguous) in NAMES.items():
        for e in by_name[name]:
            rows.setdefault(base(e), (base(e), name, category, intensity, ambiguous))
    return sorted(rows.values(), key=lambda r: r[1])


def main() -> int:
    import emoji

    rows = build()
    lines = [f"# emoji\tcldr_name\tcategory\tintensity\tambiguous: built by scripts/build_emoji.py from the emoji "
             f"package {emoji.__version__} (BSD licence; CLDR names); categories are the project's own"]
    lines += [f"{e}\t{name}\t{category}\t{intensity}\t{int(ambiguous)}"
              for e, name, category, intensity, ambiguous in rows]
    OUT.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {len(rows)} emoji to {OUT}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
