"""docs/interop.md: poles and step responses of the linear models, eigenvalues against speed."""

from __future__ import annotations

from generate import Output, Workspace, md_table, section


def _model(drive: str = "thrust", steer: str = "moment"):  # type: ignore[no-untyped-def]
    import atvsim

    veh = atvsim.preset("paper-fig5")
    d = atvsim.ThrustDrive() if drive == "thrust" else atvsim.SpeedHold(speed=1.0)
    s = atvsim.SteerMoment() if steer == "moment" else atvsim.SteerServo(kp=2000.0, kd=200.0)
    return atvsim.Model(veh, atvsim.FirmGround(), d, s)


def _g(x: float, digits: int) -> str:
    """``x`` to ``digits`` significant digits, as a list of poles prints it (0 for an exact zero)."""
    return "0" if x == 0 else f"{x:.{digits}g}"


@section("interop.linear", ("interop.md",))
def linear(out: Output, ws: Workspace) -> None:
    """The poles of straight running and the servo's yaw step response, as the page's Python example."""
    import numpy as np
    import control

    import atvsim

    straight = atvsim.linearize(_model(), 1.0)
    poles = np.sort(control.poles(straight).real)
    out.num("straight_poles", "[" + ", ".join(_g(p, 6) for p in poles) + "]")
    closed = atvsim.linearize(_model("speed-hold", "servo"), 1.0)
    yaw = closed["yaw_rate", "alpha_ref"]
    out.num("servo_yaw_step", control.step_response(yaw, T=np.linspace(0, 5, 501)).outputs[-1], ".4f")


@section("interop.stability", ("interop.md",))
def stability(out: Output, ws: Workspace) -> None:
    """atvsim stability: eigenvalues of straight running at 0.2, 1, 5 m/s, backwards, and in a steady turn."""
    import numpy as np

    from atvsim.analysis.linearize import eigen_table

    model = _model()
    table = eigen_table(model, [0.2, 1.0, 5.0])
    rows = []
    for v, b in table.groupby("speed_m_s", sort=True):
        re = np.sort(b.real_1_s.to_numpy())
        zeros = int(np.sum(re == 0))
        fast, slow = re[:3], re[3:len(re) - zeros]
        rows.append([f"{v:g} m/s", ", ".join(f"{x:.0f}" for x in fast), ", ".join(f"{x:.4g}" for x in slow),
                     "0" if zeros == 3 else f"{zeros} zeros"])
    out.snippet("interop-straight-eigen", md_table(["speed", "three fast", "slow", "three zeros"], rows))
    one = np.sort(table[table.speed_m_s == 1.0].real_1_s.to_numpy())
    slow1 = float(one[3])
    out.num("slow_per_speed", slow1, ".3f")
    import atvsim

    from atvsim.core import state as S

    pt = atvsim.OperatingPoint.straight(model, 1.0)  # reversing: the straight point with v1x and inputs negated
    x = pt.state.copy()
    x[S.V1X] = -1.0
    back = atvsim.OperatingPoint(state=x, inputs={k: -val for k, val in pt.inputs.items()}, kind="straight")
    rev = np.linalg.eigvals(atvsim.linearize(model, back).A).real
    out.num("reverse", float(np.max(rev)), "+.3f")
    eps_lambda = one[:3] * 2e-5
    out.num("eps_lambda", ", ".join(f"{x:.2f}" for x in eps_lambda))
    turn = eigen_table(model, [0.5, 1.0], alpha=0.4)
    t05 = turn[turn.speed_m_s == 0.5]
    top = t05.loc[t05.real_1_s.idxmax()]
    if top.real_1_s < 0:
        osc = t05[t05.imag_1_s != 0]
        what = (f"a slow oscillation, damping {osc.damping.min():.2f}" if len(osc) else "real modes only")
        out.num("turn_05", f"is stable at 0.5 m/s ({what})")
    else:
        kind = (f"an oscillation of {abs(top.imag_1_s):.2f} rad/s" if top.imag_1_s != 0 else "a real mode")
        out.num("turn_05", f"is unstable already at 0.5 m/s ({kind} growing at {top.real_1_s:+.2f} 1/s)")
    speeds = list(np.linspace(0.5, 5.0, 10))
    tops = [eigen_table(_model(d, "servo"), speeds, alpha=0.4).real_1_s.max() for d in ("thrust", "speed-hold")]
    out.num("servo_turns", "every eigenvalue has a negative real part at every speed from 0.5 to 5 m/s, with or "
            "without the speed hold" if max(tops) < 0 else
            f"the largest real part is {tops[0]:+.3g} 1/s (thrusts held) and {tops[1]:+.3g} 1/s (speed hold) "
            "over the speeds from 0.5 to 5 m/s")
    t1 = turn[(turn.speed_m_s == 1.0) & (turn.real_1_s > 1e-9)].real_1_s.to_numpy()
    out.num("turn_unstable_1", " and ".join(f"+{x:.2f}" for x in np.sort(t1)))


@section("interop.stability_cli", ("interop.md",))
def stability_cli(out: Output, ws: Workspace) -> None:
    """The first lines of `atvsim stability --speed 0.5:5:10` (one speed's eigenvalues)."""
    cmd = "atvsim stability --vehicle paper-fig5 --terrain firm --speed 0.5"
    text = ws.atvsim(*cmd.split()[1:])
    out.snippet("interop-stability-csv", "```text\n" + text.rstrip() + "\n```")
