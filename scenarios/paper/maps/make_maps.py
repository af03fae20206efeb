#!/usr/bin/env python3
"""Writes the site maps of the paper's experiments (docs/EXPERIMENTS.md) in the ASCII .grid format.

The paper's maps are not published; these sites follow its descriptions, 1 m cells:
  fig11_open.grid      forward drive in the open (Fig. 11)
  fig12a_obstacle.grid long drive around a simple obstacle (Fig. 12a)
  fig12b_passages.grid long drive through passages with obstacles on both sides (Fig. 12b)
  fig13_parallel.grid  parallel move 5 m to the side with an obstacle in front (Fig. 13)
  fig14_parallel_rotated.grid  the same with the target rotated 180 degrees (Fig. 14)
Run from anywhere: python3 scenarios/paper/maps/make_maps.py
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))


class Site:
    def __init__(self, w, h):
        self.w, self.h = w, h
        self.cells = [[False] * w for _ in range(h)]  # cells[j][i], j from the bottom
        self.rect(0, 0, w, 1)
        self.rect(0, h - 1, w, 1)
        self.rect(0, 0, 1, h)
        self.rect(w - 1, 0, 1, h)

    def rect(self, x, y, w, h):
        """Occupies the cells [x, x + w) x [y, y + h) (world metres = cells)."""
        for j in range(max(0, y), min(self.h, y + h)):
            for i in range(max(0, x), min(self.w, x + w)):
                self.cells[j][i] = True

    def write(self, name, comment):
        rows = ["".join("#" if c else "." for c in self.cells[j]) for j in range(self.h - 1, -1, -1)]
        with open(os.path.join(HERE, name), "w") as f:
            f.write("sitenav-grid\n; " + comment + "\nresolution 1\norigin 0 0\nmap\n")
            f.write("\n".join(rows) + "\n")


def main():
    # Fig. 11: an open yard, nothing in the way.
    s = Site(80, 40)
    s.write("fig11_open.grid", "Fig. 11: forward drive in the open")

    # Fig. 12a: a long drive around one simple obstacle (a material pile) between start and goal.
    s = Site(140, 80)
    s.rect(60, 22, 22, 36)
    s.write("fig12a_obstacle.grid", "Fig. 12a: long drive around a simple obstacle")

    # Fig. 12b: a long drive through passages: container rows and walls on both sides, two gates.
    s = Site(180, 100)
    s.rect(40, 0, 4, 38)     # wall with a gate (y 38..60) ...
    s.rect(40, 60, 4, 40)
    s.rect(28, 30, 10, 6)    # ... and a container beside its approach
    s.rect(28, 64, 10, 6)
    s.rect(60, 20, 30, 8)    # container rows lining the middle passage (y 28..72)
    s.rect(60, 72, 30, 8)
    s.rect(96, 0, 4, 46)     # second wall, gate y 46..66
    s.rect(96, 66, 4, 34)
    s.rect(112, 36, 8, 8)    # material piles in the east yard
    s.rect(130, 60, 12, 10)
    s.rect(150, 20, 10, 18)
    s.write("fig12b_passages.grid", "Fig. 12b: long drive through passages with obstacles on both sides")

    # Figs. 13/14: the parallel move, 5 m to the side, an obstacle right in front of the machine.
    s = Site(90, 50)
    s.rect(40, 10, 6, 30)
    s.write("fig13_parallel.grid", "Fig. 13: parallel move 5 m to the side, an obstacle in front")

    # Fig. 14: the same move with the target rotated 180 degrees; the obstacle stands further off.
    s = Site(90, 50)
    s.rect(54, 10, 6, 30)
    s.write("fig14_parallel_rotated.grid", "Fig. 14: parallel move, target rotated 180 degrees")


if __name__ == "__main__":
    main()
