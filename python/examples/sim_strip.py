"""A strip of frames of a plan run in MuJoCo, as one PNG: the picture of the
README's simulator section (``docs/sim-demo.png``).

    rearrange demo --out demo
    MUJOCO_GL=egl python python/examples/sim_strip.py demo/instance.json demo/plan.json docs/sim-demo.png

Takes a frame in the middle of evenly spaced actions and the last one at the
end; needs the ``sim`` extra and an OpenGL context (``MUJOCO_GL=egl`` headless).
"""

import struct
import sys
import zlib

import numpy as np

import rearrange
from rearrange import sim


def write_png(path: str, image: np.ndarray) -> None:
    h, w, _ = image.shape
    raw = b"".join(b"\x00" + image[y].astype(np.uint8).tobytes() for y in range(h))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def main(instance_file: str, plan_file: str, out: str, count: int = 4) -> None:
    inst = rearrange.Instance.load(instance_file)
    plan = rearrange.Plan.from_json(open(plan_file, encoding="utf-8").read())
    report = sim.execute(inst, plan, frame_every=0.05, frame_size=(300, 400))
    print(report.message)
    by_action: dict = {}
    for t, k, img in report.frames:
        by_action.setdefault(k, []).append(img)
    wanted = [round(j * (len(plan.actions) - 1) / max(count - 1, 1)) for j in range(count)]
    picked = [by_action[k][len(by_action[k]) // 3] for k in wanted[:-1]]
    picked.append(report.frames[-1][2])
    gap = np.full((picked[0].shape[0], 6, 3), 255, dtype=np.uint8)
    strip = np.concatenate([x for img in picked for x in (img, gap)][:-1], axis=1)
    write_png(out, strip)
    print(f"{out}: actions {wanted[:-1]} under way, then the end")


if __name__ == "__main__":
    main(*sys.argv[1:4])
