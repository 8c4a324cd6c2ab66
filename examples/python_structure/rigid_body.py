#!/usr/bin/env python3
"""A structure participant in Python: a rigid body in the plane, coupled to any fluid
participant through the coupler's protocol (docs/protocol.md), with pyzmq and the Protocol
Buffers classes protoc generates from proto/coupling.proto and proto/case.proto at build time.

The body is the one of structure_rigid (same equations, to rounding): three degrees of freedom
(x, y, theta) about the centre of body.circle, interface nodes evenly spaced on the circle,
gravity, the case's fixed degrees of freedom, and Newmark's average acceleration (Eqs. 14-15,
beta = 1/4, gamma = 1/2). In a moving tank (tank_motion) it solves in the tank's frame, as
structure_rigid does. It writes OUTPUT/structure_series.csv as structure_rigid does.

  python_structure --case CASE --output DIR [--endpoint ENDPOINT] [--keys DIR]

With a key folder (--keys or coupling.keys; a tcp endpoint needs one) the link is CURVE-
authenticated and encrypted: structure.public and structure.secret are this side's pair,
coupler.public the coupler's key (docs/protocol.md, "Security").
"""
import argparse
import math
import os
import signal
import stat
import sys
import time

import zmq
from google.protobuf import text_format

import case_pb2
import coupling_pb2 as wire

PROTOCOL_VERSION = 2
NAME = "python_structure"


class TankMotion:
    """The prescribed motion of the tank (case field tank_motion) and the body force it puts on a
    body in the tank's frame, as common/tank_motion.hpp writes it: with omega = theta' and
    alpha = theta'', f = R^T (g - s'') - alpha z x (x - c) - 2 omega z x x' + omega^2 (x - c)."""

    def __init__(self, cfg):
        self.motion = cfg.tank_motion
        self.gravity = (cfg.gravity.x, cfg.gravity.y)
        self.moving = cfg.HasField("tank_motion")

    @staticmethod
    def harmonic(h, scale, t):
        """q, q', q'' of amplitude sin(2 pi t / period + phase) over its cycles, then going on at
        the last rate."""
        if h.amplitude == 0.0:
            return 0.0, 0.0, 0.0
        omega, a = 2.0 * math.pi / h.period, scale * h.amplitude
        phase = h.phase * math.pi / 180.0
        end = h.cycles * h.period if h.cycles > 0.0 else math.inf
        tau = min(t, end)
        q = a * math.sin(omega * tau + phase)
        rate = a * omega * math.cos(omega * tau + phase)
        acceleration = -a * omega * omega * math.sin(omega * tau + phase)
        if t >= end:
            q += rate * (t - end)
            acceleration = 0.0
        return q, rate, acceleration

    def pose(self, t):
        """The tank's sway and heave (m) and roll (rad) at t."""
        m = self.motion
        return (self.harmonic(m.sway, 1.0, t)[0], self.harmonic(m.heave, 1.0, t)[0],
                self.harmonic(m.roll, math.pi / 180.0, t)[0])

    def frame(self, t):
        """(R^T (g - s''), omega, alpha, roll centre) at t."""
        if not self.moving:
            return self.gravity, 0.0, 0.0, (0.0, 0.0)
        m = self.motion
        sway, heave = self.harmonic(m.sway, 1.0, t), self.harmonic(m.heave, 1.0, t)
        roll = self.harmonic(m.roll, math.pi / 180.0, t)
        gx, gy = self.gravity[0] - sway[2], self.gravity[1] - heave[2]
        c, s = math.cos(roll[0]), math.sin(roll[0])
        centre = (m.roll_center.x, m.roll_center.y)
        return (c * gx + s * gy, -s * gx + c * gy), roll[1], roll[2], centre

    @staticmethod
    def body_force(frame, x, u):
        """The frame's force per unit mass at x moving at u, both in the tank's frame."""
        uniform, omega, alpha, centre = frame
        rx, ry = x[0] - centre[0], x[1] - centre[1]
        return (uniform[0] + alpha * ry + 2.0 * omega * u[1] + omega * omega * rx,
                uniform[1] - alpha * rx - 2.0 * omega * u[0] + omega * omega * ry)


class RigidBody:
    """x, y, theta of the centre; velocities; accelerations; the nodes' offsets from the centre."""

    def __init__(self, cfg):
        r, c = cfg.structure.rigid, cfg.body.circle
        self.mass = (r.mass, r.mass, r.moment_of_inertia)
        self.free = tuple(0.0 if fixed else 1.0 for fixed in (r.fix_x, r.fix_y, r.fix_rotation))
        self.forced = r.forced_motion
        self.tank = TankMotion(cfg)
        v0 = cfg.body.initial_velocity
        self.q = [c.center.x, c.center.y, 0.0]
        self.v = [v0.x * self.free[0], v0.y * self.free[1], 0.0]
        self.a = self.acceleration((0.0, 0.0, 0.0), 0.0)  # replaced by the first step's load
        self.started = False
        n = r.surface_nodes
        self.offsets, self.positions0, self.normals0, self.areas, self.segments = [], [], [], [], []
        for i in range(n):
            phi = 2.0 * math.pi * i / n
            nx, ny = math.cos(phi), math.sin(phi)
            self.offsets += [c.radius * nx, c.radius * ny]
            self.positions0 += [self.q[0] + c.radius * nx, self.q[1] + c.radius * ny]
            self.normals0 += [nx, ny]
            self.areas.append(2.0 * math.pi * c.radius / n)
            self.segments += [i, (i + 1) % n]

    def nodes(self):
        return len(self.areas)

    def rotated_offset(self, i, c, s):
        ox, oy = self.offsets[2 * i], self.offsets[2 * i + 1]
        return c * ox - s * oy, s * ox + c * oy

    def interface_state(self):
        """Displacement from the reference and velocity of every node, interleaved (x, y)."""
        c, s = math.cos(self.q[2]), math.sin(self.q[2])
        d, u = [], []
        for i in range(self.nodes()):
            rx, ry = self.rotated_offset(i, c, s)
            d += [self.q[0] + rx - self.positions0[2 * i], self.q[1] + ry - self.positions0[2 * i + 1]]
            u += [self.v[0] - self.v[2] * ry, self.v[1] + self.v[2] * rx]
        return d, u

    def resultant(self, load):
        """(fx, fy, torque) of the coupler's load on the current configuration: nodal pressures
        acting as -p n A on the turned surface, or nodal forces."""
        c, s = math.cos(self.q[2]), math.sin(self.q[2])
        pressure = len(load.pressure) > 0
        f = [0.0, 0.0, 0.0]
        for i in range(self.nodes()):
            rx, ry = self.rotated_offset(i, c, s)
            if pressure:
                nx, ny = self.normals0[2 * i], self.normals0[2 * i + 1]
                fx = -load.pressure[i] * (c * nx - s * ny) * self.areas[i]
                fy = -load.pressure[i] * (s * nx + c * ny) * self.areas[i]
            else:
                fx, fy = load.nodal_force[2 * i], load.nodal_force[2 * i + 1]
            f[0] += fx
            f[1] += fy
            f[2] += rx * fy - ry * fx
        return f

    def acceleration(self, fluid_load, t):
        """Gravity, and in a moving tank the frame's forces at t (the step's end) on the centre as
        it was at the step's start, with the Euler moment -I alpha."""
        if self.forced:
            return [0.0, 0.0, 0.0]
        frame = self.tank.frame(t)
        b = TankMotion.body_force(frame, self.q[:2], self.v[:2])
        body = (self.mass[0] * b[0], self.mass[1] * b[1], -self.mass[2] * frame[2])
        return [(fluid_load[k] + body[k]) / self.mass[k] * self.free[k] for k in range(3)]

    def step(self, dt, fluid_load, t_end):
        """Eq. 15 with beta = 1/4, then Eq. 14 with gamma = 1/2."""
        a_new = self.acceleration(fluid_load, t_end)
        if not self.started:  # the load at t = 0 is first known now
            self.a = a_new
        self.started = True
        for k in range(3):
            self.q[k] += dt * self.v[k] + 0.25 * dt * dt * (self.a[k] + a_new[k])
            self.v[k] += 0.5 * dt * (self.a[k] + a_new[k])
        self.a = a_new

    def state(self):
        return (list(self.q), list(self.v), list(self.a), self.started)

    def restore(self, state):
        self.q, self.v, self.a = (list(x) for x in state[:3])
        self.started = state[3]


class CouplerLink:
    """The DEALER socket to the coupler: one Envelope a frame, heartbeats while waiting, and the
    coupler's silence or error as a failure."""

    def __init__(self, endpoint, timing, keys):
        self.heartbeat, self.timeout, self.connect_timeout = timing
        self.socket = zmq.Context.instance().socket(zmq.DEALER)
        self.socket.setsockopt(zmq.LINGER, 2000)
        if keys:
            self.socket.curve_serverkey = read_key(keys, "coupler.public")
            self.socket.curve_publickey = read_key(keys, "structure.public")
            self.socket.curve_secretkey = read_key(keys, "structure.secret")
        elif endpoint.startswith("tcp://"):
            raise ValueError(f"endpoint {endpoint} is tcp: it needs the run's CURVE keys "
                             "(--keys DIR or coupling.keys)")
        self.socket.connect(endpoint)
        self.waiting = 0.0

    def send(self, **body):
        envelope = wire.Envelope(protocol_version=PROTOCOL_VERSION, **body)
        self.socket.send(envelope.SerializeToString())

    def receive(self, kind, patience=None):
        """The next message of the given kind; heartbeats are answered, anything else fails."""
        patience = patience or self.timeout
        started = last_heard = time.monotonic()
        while True:
            if self.socket.poll(int(self.heartbeat * 1000)):
                envelope = wire.Envelope()
                envelope.ParseFromString(self.socket.recv())
                last_heard = time.monotonic()
                got = envelope.WhichOneof("body")
                if got == kind:
                    self.waiting += time.monotonic() - started
                    return getattr(envelope, kind)
                if got == "error":
                    raise CouplerGone(f"the coupler stopped the run: {envelope.error.message}")
                if got != "heartbeat":
                    raise RuntimeError(f"the coupler sent {got} where the protocol expects {kind}")
            elif time.monotonic() - last_heard > patience:
                raise CouplerGone(f"the coupler has been silent for {patience:g} s")
            self.send(heartbeat=wire.Heartbeat())


class CouplerGone(Exception):
    """The coupler ended the run or fell silent: nobody is left to tell."""


def read_key(folder, name):
    """A Z85 key of the run's key folder, as bytes."""
    path = os.path.join(folder, name)
    if name.endswith(".secret") and os.stat(path).st_mode & 0o077:
        raise ValueError(f"{path}: other users can read this secret key; chmod 600 it")
    with open(path) as f:
        key = f.readline().strip()
    if len(key) != 40:
        raise ValueError(f"{path}: not a CURVE key (40 characters of Z85 text expected)")
    return key.encode()


def load_case(path):
    cfg = case_pb2.Case()
    # Looked at first: opening a FIFO would block, a device read without end.
    if not stat.S_ISREG(os.stat(path).st_mode):
        raise ValueError(f"{path}: not a regular file; a case is a text file")
    with open(path) as f:
        text_format.Parse(f.read(), cfg)
    if not cfg.structure.HasField("rigid") or not cfg.body.HasField("circle"):
        raise ValueError(f"{path}: {NAME} needs structure.rigid and body.circle")
    if cfg.coupling.checkpoint_every > 0:
        raise ValueError(f"{path}: coupling.checkpoint_every = {cfg.coupling.checkpoint_every}: "
                         f"{NAME} writes no restart files; leave it out")
    return cfg


class Series:
    """OUTPUT/structure_series.csv, a row as it comes (the columns of structure_rigid's; in a moving
    tank the results are in its frame, and the tank's pose closes the row)."""

    def __init__(self, path, tank):
        self.tank = tank
        self.file = open(path, "w")
        pose = ",tank_x,tank_y,tank_angle" if tank.moving else ""
        self.file.write("t,x,y,theta,vx,vy,omega,fx,fy" + pose + "\n")
        self.file.flush()

    def record(self, t, body, f):
        row = [t, *body.q, *body.v, f[0], f[1], *(self.tank.pose(t) if self.tank.moving else ())]
        self.file.write(",".join("%.12g" % v for v in row) + "\n")
        self.file.flush()


def run(cfg, link, body, series):
    interface = wire.Interface(dimension=2, positions=body.positions0, normals=body.normals0,
                               areas=body.areas, connectivity=body.segments, spacing=body.areas[0])
    link.send(hello=wire.Hello(role=wire.STRUCTURE, solver_name=NAME, solver_version="1",
                               interface=interface))
    welcome = link.receive("welcome", patience=link.connect_timeout)
    step, t, load = 0, 0.0, [0.0, 0.0, 0.0]
    series.record(t, body, load)
    while True:
        link.send(dt_proposal=wire.DtProposal(step=step, time=t, dt_max=math.inf))
        decision = link.receive("dt_decision")
        if decision.stop:
            link.send(shutdown=wire.Shutdown(reason="done"))
            return step
        d, u = body.interface_state()
        link.send(state=wire.InterfaceState(step=step, time=t, displacement=d, velocity=u))
        start = body.state()
        while True:  # one pass in the explicit scheme; until converged in the implicit one
            received = link.receive("load")
            load = body.resultant(received)
            h = decision.dt / decision.subcycles
            for k in range(decision.subcycles):
                body.step(h, load, t + (k + 1) * h)
            if not welcome.implicit:
                break
            d, u = body.interface_state()
            link.send(state=wire.InterfaceState(step=step, time=t + decision.dt, displacement=d,
                                                velocity=u, iteration=received.iteration))
            if not link.receive("convergence").repeat:
                break
            body.restore(start)
        step += 1
        t += decision.dt
        if step % cfg.structure.series_every == 0:
            series.record(t, body, load)


def main():
    parser = argparse.ArgumentParser(prog=NAME, description=__doc__.split("\n\n")[0])
    parser.add_argument("--case", required=True)
    parser.add_argument("--output", required=True)
    parser.add_argument("--endpoint")
    parser.add_argument("--keys")
    parser.add_argument("--restart", help="not supported: this example writes no restart files")
    parser.add_argument("--restart-step")
    args = parser.parse_args()
    # Ctrl-C reaches every process of the run; the coupler's decision ends this one.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    link = None
    try:
        if args.restart:
            raise ValueError(f"--restart {args.restart}: {NAME} writes no restart files to resume from")
        cfg = load_case(args.case)
        k = cfg.coupling
        keys = args.keys or (os.path.join(os.path.dirname(args.case), k.keys) if k.keys else "")
        link = CouplerLink(args.endpoint or k.endpoint,
                           (k.heartbeat_interval, k.participant_timeout, k.connect_timeout), keys)
        body = RigidBody(cfg)
        series = Series(os.path.join(args.output, "structure_series.csv"), body.tank)
        started = time.monotonic()
        steps = run(cfg, link, body, series)
        wall = time.monotonic() - started
        print(f"{NAME}: profile: {wall:.1f} s wall over {steps} steps: own work "
              f"{wall - link.waiting:.2f} s, waiting for the coupler {link.waiting:.1f} s",
              file=sys.stderr)
        return 0
    except CouplerGone as e:
        print(f"{NAME}: error: {e}", file=sys.stderr)
        return 1
    except Exception as e:  # this solver's failure: the coupler is told, then the run ends
        print(f"{NAME}: error: {e}", file=sys.stderr)
        if link is not None:
            link.send(error=wire.Error(code=wire.Error.SOLVER_FAILURE, message=str(e),
                                       role=wire.STRUCTURE, solver_name=NAME))
        return 1


if __name__ == "__main__":
    sys.exit(main())
