"""``vcm face``: animate a message into a GLB (and a sheet or GIF), draw the contact sheet, fetch assets."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from vcm_core.cli_command import Command, number_in
from vcm_core.errors import InputError, VcmError
from vcm_face import DEFAULT_FPS, DEFAULT_WPM, FPS_RANGE, WPM_RANGE


def _configure(p: argparse.ArgumentParser) -> None:
    from vcm_core.components import EMOTIONS

    sub = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    a = sub.add_parser("animate", help="a message (or several) as a talking-head GLB")
    a.add_argument("--text", action="append",
                   help="the message; repeat for a conversation (one clip per message, the mood carries over)")
    a.add_argument("--analysis", type=Path,
                   help="the Emotion Analyser's results to use: a JSON object, or JSON lines, as "
                        "'vcm emotion analyse --json/--jsonl' prints them ('-' for stdin); their 'text' is "
                        "the message unless --text is given")
    a.add_argument("-o", "--output", type=Path, required=True, help="the GLB to write")
    a.add_argument("--sheet", type=Path, help="also write the contact sheet PNG of this head")
    a.add_argument("--video", type=Path, help="also write an animated GIF of the messages")
    a.add_argument("--emotion", choices=EMOTIONS, help="use this emotion instead of the Emotion Analyser")
    a.add_argument("--intensity", type=int, default=2, choices=(0, 1, 2, 3), help="with --emotion (default 2)")
    a.add_argument("--seed", type=int, default=None, help="a per-user head: proportions and colours from a seed")
    a.add_argument("--head", type=Path, help="drive this head mesh (OBJ, GLB, ...) with the default rig")
    a.add_argument("--up", choices=("y", "z"), default="y", help="the --head file's up axis (default y)")
    a.add_argument("--no-hair", action="store_true",
                   help="give the --head mesh brows and lid lines but no hair shell (it has hair of its own)")
    (slowest, fastest), (fewest, most) = WPM_RANGE, FPS_RANGE
    a.add_argument("--wpm", type=number_in(float, slowest, fastest), default=DEFAULT_WPM,
                   help=f"speaking rate in words per minute, {slowest:g} to {fastest:g} (default {DEFAULT_WPM:g})")
    a.add_argument("--fps", type=number_in(float, fewest, most), default=DEFAULT_FPS,
                   help=f"animation sample rate, {fewest:g} to {most:g} (default {DEFAULT_FPS:g})")
    a.add_argument("--phonemes", choices=("cmudict", "espeak"), default="cmudict",
                   help="cmudict: the CMU dictionary and a duration model (default); espeak: espeak-ng's "
                        "phonemes and timings (needs espeak-ng installed)")
    s = sub.add_parser("sheet", help="the contact sheet: the neutral face and six expressions at 3, 6 and 10, "
                       "and the 16 visemes")
    s.add_argument("-o", "--output", type=Path, required=True)
    s.add_argument("--seed", type=int, default=None, help="a per-user head from a seed")
    s.add_argument("--size", type=int, default=320, metavar="PX",
                   help="the width of each expression tile in pixels, 160 to 1024 (default 320; the visemes' "
                        "tiles are three quarters of it)")
    f = sub.add_parser("fetch-assets", help="download the CC0 head and the CMU dictionary (done by set-up)")
    f.add_argument("--dest", type=Path, default=None, help="where (default: $VCM_FACE_ASSETS or the user cache)")


def _head(seed: int | None, mesh: Path | None = None, up: str = "y", hair: bool = True):
    from vcm_face.head import default_head

    head = default_head()
    if mesh is not None:
        from vcm_face.transfer import load_head_mesh, transfer_rig

        vertices, faces = load_head_mesh(mesh, up)
        head = transfer_rig(head, vertices, faces, name=mesh.stem, hair=hair)
    if seed is not None:
        from vcm_face.variation import Look, vary

        head = vary(head, Look.from_seed(seed))
    return head


def _stage(outputs: list[tuple[Path, object]]) -> None:
    """Write every output to a temporary name, then rename them all: all or nothing."""
    from vcm_core.atomic import staged_outputs

    with staged_outputs() as stage:
        for path, write in outputs:
            write(stage(path))


def _check_outputs(args: argparse.Namespace) -> None:
    """Every file the command will write can be written, before any work."""
    from vcm_core.atomic import destination_problem

    sheet_only = args.action == "sheet"  # its -o is the contact sheet
    named = [("-o", getattr(args, "output", None), ".png" if sheet_only else ".glb"),
             ("--sheet", getattr(args, "sheet", None), ".png"), ("--video", getattr(args, "video", None), ".gif")]
    for flag, path, suffix in named:
        if path is not None:
            problem = destination_problem(path, suffix)
            if problem is not None:
                raise InputError(f"{flag} {path}: {problem}")


def _run(args: argparse.Namespace) -> int:
    try:
        if args.action != "fetch-assets":
            _check_outputs(args)
        if args.action == "fetch-assets":
            from vcm_core.atomic import folder_problem
            from vcm_face.assets import asset_dir, fetch_assets

            dest = args.dest or asset_dir()
            problem = folder_problem(dest)
            if problem is not None:
                raise InputError(f"--dest {dest}: {problem}")
            written = fetch_assets(dest)
            print(f"{dest}: {len(written)} files (MakeHuman head and Face Units, CC0; CMU dictionary, BSD-style)")
            return 0
        if args.action == "sheet":
            from vcm_face.render import write_png
            from vcm_face.talk import sheet_image

            image = sheet_image(_head(args.seed), tile_px=args.size)
            _stage([(args.output, lambda tmp: write_png(tmp, image))])
            print(f"{args.output}: {image.shape[1]}x{image.shape[0]} contact sheet")
            return 0
        return _animate(args)
    except (VcmError, LookupError, ValueError) as exc:
        print(f"vcm face: error: {exc}", file=sys.stderr)
        return 2


def _animate(args: argparse.Namespace) -> int:
    from vcm_core.export.gltf_scene import build
    from vcm_face.talk import perform, talking_scene

    analyses = _read_analyses(args.analysis) if args.analysis else None
    texts = args.text or ([a["text"] for a in analyses] if analyses else None)
    if not texts:
        raise InputError("give the message with --text, or analyses with --analysis")
    for text in texts:
        if len(text) > 20_000:
            raise InputError(f"a message of {len(text)} characters is too long to speak (at most 20,000)")
    head = _head(args.seed, args.head, args.up, hair=not args.no_hair)
    messages = perform(head, texts, emotion=args.emotion, intensity=args.intensity, wpm=args.wpm,
                       fps=args.fps, seed=args.seed or 0, phonemizer=args.phonemes, analyses=analyses)
    scene = talking_scene(head, messages)
    builder = build(scene)
    outputs = [(args.output, lambda tmp: tmp.write_bytes(builder.glb()))]
    if args.sheet:
        from vcm_face.render import write_png
        from vcm_face.talk import sheet_image

        image = sheet_image(head)
        outputs.append((args.sheet, lambda tmp: write_png(tmp, image)))
    if args.video:
        from vcm_face.render import write_gif
        from vcm_face.talk import video_frames

        outputs.append((args.video, lambda tmp: write_gif(tmp, video_frames(head, messages), 15.0)))
    _stage(outputs)
    for m in messages:
        print(f"{m.performance.duration:5.2f} s  {m.analysis.get('emotion') or 'neutral':8} "
              f"{m.analysis.get('intensity') or 0}  {m.text}")
    print(f"{args.output}: {len(messages)} clip(s)" + "".join(f", {p}" for p in (args.sheet, args.video) if p))
    return 0


#: The most of an --analysis file read: a device such as /dev/zero never ends.
MAX_ANALYSIS_BYTES = 256 << 20


def _read_analyses(path: Path) -> list[dict]:
    """Analyser results from a JSON document or JSON lines; errors name the file and line."""
    import json

    from vcm_core.filenames import TooLarge, read_text_at_most

    name = "<stdin>" if str(path) == "-" else str(path)
    if str(path) == "-" and sys.stdin is None:  # started with stdin closed (<&-)
        raise InputError("<stdin>: stdin is closed")
    try:
        text = sys.stdin.read() if str(path) == "-" else read_text_at_most(path, MAX_ANALYSIS_BYTES)
    except TooLarge:
        raise InputError(f"{name}: more than {MAX_ANALYSIS_BYTES >> 20} MiB, not analyses") from None
    except OSError as exc:
        raise InputError(f"{name}: cannot read: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"{name}: not UTF-8 text (byte {exc.start}: {exc.reason})") from None
    try:
        found = [json.loads(text)]
    except ValueError:
        found = []
        for lineno, line in enumerate(text.splitlines(), 1):
            if not line.strip():
                continue
            try:
                found.append(json.loads(line))
            except ValueError as exc:
                raise InputError(f"{name}:{lineno}: not JSON: {exc.msg}") from None
    found = [x for item in found for x in (item if isinstance(item, list) else [item])]
    for k, item in enumerate(found, 1):
        if not isinstance(item, dict) or not isinstance(item.get("text"), str) or \
                not isinstance(item.get("sentences"), list):
            raise InputError(f"{name}: analysis {k} is not an Emotion Analyser result "
                             "(an object with 'text' and 'sentences')")
    if not found:
        raise InputError(f"{name}: no analyses")
    return found


COMMAND = Command("face", "talking heads: animate a message into a GLB, draw the contact sheet", _configure, _run)
