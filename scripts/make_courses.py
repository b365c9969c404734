#!/usr/bin/env python3
"""Writes the tunnel and platform courses (`courses/tunnels/`, 7 and 10
long, and `courses/platforms/`, held out: nothing is taught on them) and
the worlds the teachers examine on (`courses/teach/{obstacles,tunnels,platforms}/`:
small robots, and every robot through tunnels 3 and 5 long). A throwaway generator:
the files it writes are committed, nothing in the build runs it.

    python3 scripts/make_courses.py

A tunnel: the robot on the floor, one empty column, then a passage `h`
high and `L` long under rock that reaches one row above the robot (or
two above the passage, whichever is higher), so climbing over it is no
shorter than passing under. The goal: the centre of mass past the
tunnel's east end. A platform: a step `p` high, one empty column east
of the robot, that runs on; the goal: the robot on it (the centre of
mass two columns past the robot's start width).
"""
import os

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def write(path, comment, goal, grid):
    with open(os.path.join(ROOT, path), "w") as f:
        for line in comment:
            f.write(f"// {line}\n")
        f.write(f"goal {goal}\n")
        width = max(len(r) for r in grid)
        for r in grid:
            f.write(r.ljust(width, ".") + "\n")
        f.write("=" * width + "\n")


def tunnel(rows, cols, h, length):
    start = cols + 1  # one empty column
    end = start + length - 1
    top = max(rows, h + 1)  # rock from row h up to row `top` (y counted from 0)
    width = end + 3
    height = top + 1
    grid = []
    for y in range(height - 1, -1, -1):
        row = []
        for x in range(width):
            if x < cols and y < rows:
                row.append("o")
            elif start <= x <= end and h <= y <= top:
                row.append("#")
            else:
                row.append(".")
        grid.append("".join(row))
    goal = end + 1 - (cols - 1) // 2
    comment = [
        f"A {rows}×{cols} robot, one empty column, then a tunnel {h} high and {length} long",
        f"under rock from row {h} up to row {top} (row 0 stands on the floor).",
        f"The goal: the centre of mass past the tunnel's east end ({goal} cells).",
    ]
    return comment, goal, grid


def platform(rows, cols, p):
    start = cols + 1
    width = start + 2 * cols + 6
    height = max(rows, p)
    grid = []
    for y in range(height - 1, -1, -1):
        row = []
        for x in range(width):
            if x < cols and y < rows:
                row.append("o")
            elif x >= start and y < p:
                row.append("#")
            else:
                row.append(".")
        grid.append("".join(row))
    goal = cols + 2
    comment = [
        f"A {rows}×{cols} robot climbs onto a platform {p} high that starts one cell east",
        f"of it and runs on. The goal: the robot on the platform ({goal} cells).",
    ]
    return comment, goal, grid


def obstacles(rows, cols, blocks):
    """A robot and obstacle blocks (x offset east of the robot, width,
    height); the goal past the last one, as the courses at the top of
    `courses/` and `sim::generated_courses` set it."""
    cells = set()
    last = 0
    for (dx, w, h) in blocks:
        for x in range(cols + dx, cols + dx + w):
            for y in range(h):
                cells.add((x, y))
            last = max(last, x)
    width = last + 3
    height = max(rows, max(h for (_, _, h) in blocks))
    grid = []
    for y in range(height - 1, -1, -1):
        grid.append("".join(
            "o" if x < cols and y < rows else "#" if (x, y) in cells else "."
            for x in range(width)))
    goal = max(last + 1 - (cols - 1) // 2, 5)
    shown = ", ".join(f"{w}×{h} at {dx} cells" for (dx, w, h) in blocks)
    comment = [
        f"A {rows}×{cols} robot and obstacles (width×height, gap from the robot): {shown}.",
        f"The goal: past the last one ({goal} cells).",
    ]
    return comment, goal, grid


def main():
    for d in ["courses/tunnels", "courses/platforms", "courses/teach/obstacles",
              "courses/teach/tunnels", "courses/teach/platforms"]:
        os.makedirs(os.path.join(ROOT, d), exist_ok=True)
    small = [(2, 2), (2, 3), (3, 2)]
    # The planner teaches on these (small robots, short tunnels, low platforms).
    teach_tunnels = [(r, c, h, l) for (r, c) in small for h in (2, 3) for l in (3, 4)]
    for (r, c, h, l) in teach_tunnels:
        write(f"courses/teach/tunnels/tunnel-{r}x{c}-h{h}-l{l}.world", *tunnel(r, c, h, l))
    for (r, c) in small:
        for p in (1, 2):
            write(f"courses/teach/platforms/platform-{r}x{c}-p{p}.world", *platform(r, c, p))
    obstacle_sets = {
        "one": [(1, 1, 1)],
        "wide": [(1, 2, 1)],
        "tall": [(1, 1, 2)],
        "two": [(1, 1, 1), (3, 1, 1)],
    }
    for (r, c) in small:
        for name, blocks in obstacle_sets.items():
            write(f"courses/teach/obstacles/obstacle-{r}x{c}-{name}.world", *obstacles(r, c, blocks))
    # Held out: nothing is taught on these.
    robots = [(2, 2), (2, 3), (3, 2), (3, 3), (4, 4), (5, 5), (6, 6)]
    for (r, c) in robots:
        for h in (2, 3):
            for l in (3, 5, 7, 10):
                if (r, c, h, l) in teach_tunnels:
                    continue
                # Tunnels 3 and 5 long are the repair teacher's examination
                # (courses/teach/tunnels/); 7 and 10 long are held out.
                folder = "courses/teach/tunnels" if l in (3, 5) else "courses/tunnels"
                write(f"{folder}/tunnel-{r}x{c}-h{h}-l{l:02}.world", *tunnel(r, c, h, l))
        for p in (1, 2, 3):
            if (r, c) in small and p < 3:
                continue
            write(f"courses/platforms/platform-{r}x{c}-p{p}.world", *platform(r, c, p))


if __name__ == "__main__":
    main()
