"""Joint histories for the record and replay tests (not a test itself): reading 'q1 .. qn t=MS'
records (arm-record's recordings, arm-bus-sim --trace's traces), a hand plan in joint degrees
turned into arm-bus-sim --hand lines through the model's actuators and the registry's position
unit, and the fit of one history against another shifted in time.

A plan is {joint (1-based): [(t_s, q_deg), ...]}: the joint's angle at those times, linear in
between, held before the first point and after the last (what the simulator's hand does to the
servo's raw position, and raw is linear in the joint angle: raw = zero + direction * units * q).
"""
import bisect
import math
import pathlib
import subprocess
import tomllib


def smooth_plan(ramps, step_s=0.05):
    """A plan of smooth moves, as a hand makes them: {joint: [(t0, t1, q0, q1), ...]} (in time
    order, each from where the one before ended) as points every step_s, each move a half cosine
    from q0 to q1 (zero velocity at both ends; peak velocity pi/2 (q1 - q0) / (t1 - t0), peak
    acceleration (pi / (t1 - t0))^2 |q1 - q0| / 2). Between two points the plan is linear, as the
    simulator's hand is."""
    plan = {}
    for joint, moves in ramps.items():
        points = []
        for t0, t1, q0, q1 in moves:
            n = max(1, round((t1 - t0) / step_s))
            for k in range(n + 1):
                t = t0 + (t1 - t0) * k / n
                points.append((t, q0 + (q1 - q0) * (1 - math.cos(math.pi * k / n)) / 2))
        plan[joint] = points
    return plan


def read_history(path):
    """[(t_ms, [q1 .. qn])] of a file of 'q1 .. qn t=MS' records."""
    rows = []
    for line in pathlib.Path(path).read_text().splitlines():
        words = line.split()
        if not words or not words[-1].startswith("t="):
            raise ValueError(f"{path}: not a timed joint record: {line!r}")
        rows.append((float(words[-1][2:]), [float(w) for w in words[:-1]]))
    return rows


def model_toml(bin_dir, model):
    """The model as arm-fk --print-model writes it (the one source of its actuators)."""
    text = subprocess.run([f"{bin_dir}/arm-fk", "--print-model", model], check=True,
                          capture_output=True, text=True).stdout
    return tomllib.loads(text)


def deg_per_tick(src_dir, servo):
    """The registry's present_position unit of a servo model [deg per raw unit]."""
    data = tomllib.loads(pathlib.Path(f"{src_dir}/data/servos/{servo}.toml").read_text())
    return data["conversion"]["position_deg_per_tick"]


def hand_lines(model, src_dir, plan):
    """arm-bus-sim --hand lines ('t_s id deg') moving each planned joint's first servo."""
    out = []
    for joint, points in plan.items():
        act = model["joint"][joint - 1]["actuator"]
        dev = act["devices"][0]
        # A Protocol 1.0 model that names no servo has RX-64s (the thesis arm; lib/src/monitor/
        # joint_source.cpp, kUnnamedProtocol1Servo).
        tick = deg_per_tick(src_dir, act.get("servo", "RX-64"))
        for t, q in points:
            raw = act["zero_units"] + dev["direction"] * act["units_per_degree"] * q
            out.append(f"{t:g} {dev['id']} {raw * tick:.6f}")
    return "\n".join(out) + "\n"


def resolution_deg(model, joint):
    """One raw unit of a joint's servo, in joint degrees: the simulator's resolution."""
    return 1 / model["joint"][joint - 1]["actuator"]["units_per_degree"]


def plan_value(points, t_s):
    """The planned angle at t_s [deg]."""
    times = [p[0] for p in points]
    i = bisect.bisect_right(times, t_s)
    if i == 0:
        return points[0][1]
    if i == len(points):
        return points[-1][1]
    (t0, q0), (t1, q1) = points[i - 1], points[i]
    return q0 + (q1 - q0) * (t_s - t0) / (t1 - t0)


def plan_errors(history, plan, joints, offset_ms):
    """Per record, the largest |q - plan| over the planned joints, the record at t + offset."""
    errors = []
    for t_ms, q in history:
        t_s = (t_ms + offset_ms) / 1e3
        errors.append(max(abs(q[j - 1] - plan_value(plan[j], t_s)) for j in plan if j <= joints))
    return errors


def best_offset(history, plan, joints, lo_ms, hi_ms):
    """The shift [ms] in [lo, hi] that puts the history closest to the plan (least RMS error),
    and its RMS and largest error [deg]: a 20 ms grid, then 0.5 ms steps around its best."""
    def score(d):
        e = plan_errors(history, plan, joints, d)
        return (d, math.sqrt(sum(x * x for x in e) / len(e)), max(e))

    def search(lo, hi, step):
        n = int((hi - lo) / step)
        return min((score(lo + k * step) for k in range(n + 1)), key=lambda r: r[1])

    coarse = search(lo_ms, hi_ms, 20.0)
    return search(max(lo_ms, coarse[0] - 20), min(hi_ms, coarse[0] + 20), 0.5)


if __name__ == "__main__":
    # python3 joint_history.py hand BIN_DIR SRC_DIR MODEL PLAN: the plan's arm-bus-sim --hand lines.
    import ast
    import sys
    _, verb, bin_dir, src_dir, model_name, plan_text = sys.argv
    assert verb == "hand", f"unknown verb {verb!r}"
    print(hand_lines(model_toml(bin_dir, model_name), src_dir, ast.literal_eval(plan_text)), end="")
