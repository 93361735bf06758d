"""A memory model without the Bessel mode form, for the tests that need one refused: the integrand
J_1(|d|) e^{-|d|} d/|d| (d = x - x(t - sigma)) is not c grad_x J_0(k |d|)."""
import sympy as sp


def damped_j1():
    from rayleigh_walker import PlanarModel
    x, y, vx, vy, xs, ys, s = sp.symbols("x y v_x v_y x_s y_s sigma", real=True)
    dist = sp.sqrt((x - xs) ** 2 + (y - ys) ** 2)
    return PlanarModel(name="damped-j1", position=(x, y), velocity=(vx, vy), acceleration=(-vx - x, -vy - y),
                       parameters={}, memory=tuple(sp.besselj(1, dist) * sp.exp(-dist) * (c - cs) / dist
                                                   for c, cs in ((x, xs), (y, ys))),
                       lagged=(xs, ys), lag=s, weight=sp.exp(-s), search={"radius": (0, 3), "speed": (0, 2)})
