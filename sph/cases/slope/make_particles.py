"""Writes terrain.csv and particles.csv of the small slope example (python3 make_particles.py)."""
import math

dx = 0.05
terrain = [(-0.5, 2.25), (0.0, 2.25), (4.0, 0.25), (25.0, 0.25)]
with open("terrain.csv", "w") as f:
    f.write("x,y\n")
    for x, y in terrain:
        f.write(f"{x},{y}\n")


def ground(x: float) -> float:
    for (x0, y0), (x1, y1) in zip(terrain, terrain[1:]):
        if x0 <= x <= x1:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    return terrain[-1][1]


with open("particles.csv", "w") as f:
    f.write("x,y,S\n")
    for i in range(int(1.6 / dx)):
        x = (i + 0.5) * dx
        for j in range(int(3.0 / dx)):
            y = (j + 0.5) * dx
            # a 0.4 m thick layer parallel to the slope, at least dx/2 above the terrain
            depth = (y - ground(x)) * math.cos(math.atan(0.5))
            if dx / 2 <= depth <= 0.4:
                f.write(f"{x:.6f},{y:.6f},{0.25 if x < 0.8 else 0.36}\n")
