"""A real window: Xvfb on a free display, the lockstep plant with its viewer
on SDL's x11 driver (no daemon: the plant waits at its rest pose), the
screen grabbed with `xwd -root` and parsed here (XWD, ZPixmap). Writes the
grab as PNG and prints one JSON line: the window's place on the screen (the
white rectangle on Xvfb's black root) and the pixels at the arm's EE and
link middles. Run inside tests/netns-run.

    xwindow.py GRAB_PNG"""
import json
import os
import signal
import struct
import subprocess
import sys
import time

import numpy as np

HEADER = ("header_size file_version pixmap_format pixmap_depth pixmap_width pixmap_height xoffset "
          "byte_order bitmap_unit bitmap_bit_order bitmap_pad bits_per_pixel bytes_per_line visual_class "
          "red_mask green_mask blue_mask bits_per_rgb colormap_entries ncolors window_width window_height "
          "window_x window_y window_bdrwidth").split()


def parse_xwd(data):
    """(height x width x 3 uint8 RGB) of a 24/32-bit TrueColor ZPixmap XWD dump."""
    h = dict(zip(HEADER, struct.unpack(">25I", data[:100])))
    w, ht, bpl = h["pixmap_width"], h["pixmap_height"], h["bytes_per_line"]
    bpp = h["bits_per_pixel"] // 8   # Xvfb depth 24: 3 bytes a pixel, rows padded to 4 w bytes
    if h["file_version"] != 7 or h["pixmap_format"] != 2 or bpp not in (3, 4) or bpl < bpp * w:
        raise ValueError(f"unsupported XWD (not a 24/32-bit ZPixmap): {h}")
    off = h["header_size"] + 12 * h["ncolors"]
    raw = np.frombuffer(data[off:off + ht * bpl], dtype=np.uint8).reshape(ht, bpl)[:, :bpp * w]
    raw = raw.reshape(ht, w, bpp).astype(np.uint32)
    order = range(bpp) if h["byte_order"] == 0 else range(bpp - 1, -1, -1)   # LSBFirst: byte 0 lowest
    px = sum(raw[..., i] << (8 * k) for k, i in enumerate(order))
    rgb = []
    for m in (h["red_mask"], h["green_mask"], h["blue_mask"]):
        shift = (m & -m).bit_length() - 1
        rgb.append(((px & m) >> shift).astype(np.uint8))
    return np.stack(rgb, axis=-1)


def free_display():
    for n in range(90, 200):
        if not os.path.exists(f"/tmp/.X{n}-lock") and not os.path.exists(f"/tmp/.X11-unix/X{n}"):
            return n
    raise RuntimeError("no free X display number in 90..199")


def main():
    grab_png = sys.argv[1]
    n = free_display()
    disp = f":{n}"
    xvfb = subprocess.Popen(["Xvfb", disp, "-screen", "0", "800x700x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    out = {"display": disp}
    plant = None
    try:
        t_end = time.monotonic() + 10
        while not os.path.exists(f"/tmp/.X11-unix/X{n}") and time.monotonic() < t_end:
            time.sleep(0.05)
        env = dict(os.environ, DISPLAY=disp, SDL_VIDEODRIVER="x11")
        plant = subprocess.Popen([sys.executable, "-m", "armctl_pygame.main", "--plant", "threejoint", "--prefix", "XW",
                                  "--clock", "lockstep", "--view", "--quiet"], env=env,
                                 stderr=subprocess.PIPE, text=True)
        from armctl import arms
        from armctl_pygame.viewer import EE, LINK, SIZE, View
        arm = arms.load("threejoint")
        v = View(arm, "xy")
        q = arm.q_rest
        pts = {"EE": arm.Tx("EE", q)}
        for a, b in (("joint0:anchor", "joint1:anchor"), ("joint1:anchor", "joint2:anchor"), ("joint2:anchor", "EE")):
            pts[a + "-" + b] = 0.5 * (arm.Tx(a, q) + arm.Tx(b, q))
        t_end = time.monotonic() + 20
        img = None
        while time.monotonic() < t_end:
            time.sleep(0.3)
            g = subprocess.run(["xwd", "-root", "-silent", "-display", disp], capture_output=True, timeout=20)
            if g.returncode != 0:
                continue
            img = parse_xwd(g.stdout)
            white = np.all(img == 255, axis=-1)
            if white.sum() < 0.5 * SIZE[0] * SIZE[1]:
                continue      # no window yet
            ys, xs = np.nonzero(white)
            x0, y0 = int(xs.min()), int(ys.min())
            got = {k: img[y0 + v.px(p)[1], x0 + v.px(p)[0]].tolist() for k, p in pts.items()}
            out.update(window=[x0, y0, int(xs.max()) - x0 + 1, int(ys.max()) - y0 + 1], pixels=got,
                       want={"EE": list(EE), "LINK": list(LINK)}, screen=list(img.shape[:2]))
            if got["EE"] == list(EE):
                break
        if img is not None:
            import pygame
            pygame.image.save(pygame.surfarray.make_surface(img.swapaxes(0, 1)), grab_png)
            out["grab"] = grab_png
    except Exception as e:
        out["error"] = f"{type(e).__name__}: {e}"
    finally:
        if plant is not None:
            plant.send_signal(signal.SIGTERM)
            out["plant_rc"] = plant.wait(15)
            out["plant_stderr"] = plant.stderr.read()[-400:]
        xvfb.send_signal(signal.SIGTERM)
        xvfb.wait(10)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
