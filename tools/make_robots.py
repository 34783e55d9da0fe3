#!/usr/bin/env python3
"""Write the shipped URDF robots under scenes/robots/.

    python3 tools/make_robots.py

cube_hopper/cube_hopper.urdf: the cube of scenes/cube_hopper.toml as a URDF (a 0.1 m cube of
1 kg, a flywheel of 0.2 kg, radius 0.04 m, thickness 0.01 m, at its centre on a continuous
joint about y). The masses and inertias are those of the meshes the [[body]] version is built
from: a uniform box, m (b^2 + c^2) / 12; the flywheel a prism on the regular 32-gon inscribed
in its circle (the `disk` shape, `segments = 32`), whose area moment about its axis is
J = A R^2 (2 + cos(2 pi / n)) / 6 and about a diameter J / 2, so
I_axial = m R^2 (2 + cos(2 pi / n)) / 6 and I_diameter = I_axial / 2 + m t^2 / 12.

paper_hopper/paper_hopper.urdf: the seed paper's vertical hopper (Sakamoto et al., Table 1,
scenes/data/sakamoto_table1_parameters.csv: Mb, mj, w, h0, b, d) with the body box and natural
length of scenes/paper_vertical.toml (0.1 x 0.1 x 0.04 m, L = 0.08 m): the link `stepper` (the
plate, h0 along x, w along y, b along z), the link `body` above it, and the prismatic joint
`spring` along z between them, its origin at the compressed length L - d. Its limits are the
stroke's ends: lower where the body's bottom face meets the plate's top face, upper at the
natural length (the spring lock's stop). Both links are uniform boxes: I = m (b^2 + c^2) / 12.
The spring, its precompression and the lock are the scene's (scenes/paper_hopper_urdf.toml,
`[robot_joint.spring]`): a URDF joint has none.

hexapod/hexapod.urdf: a 12-DOF hexapod (hexapod() below): an 18 cm body, six legs of two
joints each (`*_yaw` about the vertical, positive swinging the foot forward; `*_lift` about the
body's long axis, positive lifting the foot), each leg ending in a flat disk foot of ~1000
facets (hexapod/foot.obj). scenes/drives/hexapod_*.csv: its alternating-tripod gait table
(hexapod_gait() below).
"""

import csv
import math
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent


def cube_hopper() -> str:
    a, m_cube = 0.1, 1.0
    r, t, m_wheel, n = 0.04, 0.01, 0.2, 32
    i_cube = m_cube * (a * a + a * a) / 12.0
    i_axial = m_wheel * r * r * (2.0 + math.cos(2.0 * math.pi / n)) / 6.0
    i_diam = 0.5 * i_axial + m_wheel * t * t / 12.0
    # The wheel link's frame is the cube's; its axis is y, so the disk's axial moment is Iyy.
    return f"""<?xml version="1.0"?>
<!-- Written by tools/make_robots.py: the cube of scenes/cube_hopper.toml. -->
<robot name="cube_hopper">
  <link name="cube">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="{m_cube!r}"/>
      <inertia ixx="{i_cube!r}" ixy="0" ixz="0" iyy="{i_cube!r}" iyz="0" izz="{i_cube!r}"/>
    </inertial>
    <visual><geometry><box size="{a!r} {a!r} {a!r}"/></geometry></visual>
    <collision><geometry><box size="{a!r} {a!r} {a!r}"/></geometry></collision>
  </link>
  <link name="wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="{m_wheel!r}"/>
      <inertia ixx="{i_diam!r}" ixy="0" ixz="0" iyy="{i_axial!r}" iyz="0" izz="{i_diam!r}"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="{math.pi / 2!r} 0 0"/>
      <geometry><cylinder radius="{r!r}" length="{t!r}"/></geometry>
    </visual>
  </link>
  <joint name="axle" type="continuous">
    <parent link="cube"/>
    <child link="wheel"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="1.0" velocity="1000.0"/>
  </joint>
  <transmission name="axle_motor">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="axle"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wheel_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
"""


def table1() -> dict:
    path = ROOT / "scenes" / "data" / "sakamoto_table1_parameters.csv"
    rows = [r for r in path.read_text().splitlines() if not r.startswith("#")]
    return {r["symbol"]: float(r["value"]) for r in csv.DictReader(rows)}


def box_inertia_xml(m: float, x: float, y: float, z: float) -> str:
    ixx, iyy, izz = box_inertia(m, x, y, z)
    return f'<inertia ixx="{ixx!r}" ixy="0" ixz="0" iyy="{iyy!r}" iyz="0" izz="{izz!r}"/>'


def paper_hopper() -> str:
    t = table1()
    m_body, m_step, d = t["Mb"], t["mj"], t["d"]
    w, h0, b = t["w"], t["h0"], t["b"]
    body = (0.10, 0.10, 0.04)  # scenes/paper_vertical.toml, [body] size_m
    natural = 0.08  # scenes/paper_vertical.toml, hopper.natural_length_m
    start = round(natural - d, 12)
    lower = -round(start - body[2] / 2.0 - b / 2.0, 12)
    bx, by, bz = body
    return f"""<?xml version="1.0"?>
<!-- Written by tools/make_robots.py: the seed paper's hopper (Table 1). -->
<robot name="paper_hopper">
  <link name="stepper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="{m_step!r}"/>
      {box_inertia_xml(m_step, h0, w, b)}
    </inertial>
    <visual><geometry><box size="{h0!r} {w!r} {b!r}"/></geometry></visual>
    <collision><geometry><box size="{h0!r} {w!r} {b!r}"/></geometry></collision>
  </link>
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="{m_body!r}"/>
      {box_inertia_xml(m_body, bx, by, bz)}
    </inertial>
    <visual><geometry><box size="{bx!r} {by!r} {bz!r}"/></geometry></visual>
    <collision><geometry><box size="{bx!r} {by!r} {bz!r}"/></geometry></collision>
  </link>
  <joint name="spring" type="prismatic">
    <parent link="stepper"/>
    <child link="body"/>
    <origin xyz="0 0 {start!r}" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="{lower!r}" upper="{d!r}" effort="0" velocity="0"/>
  </joint>
</robot>
"""


# The hexapod's dimensions (m, kg): the body box, the hips on it, the coxa (hip yaw to hip
# lift), the leg from the lift joint to the foot's centre, the foot disk.
BODY = (0.18, 0.10, 0.04)
M_BODY = 1.2
HIP_X = (0.07, 0.0, -0.07)
HIP_Y = 0.05
COXA = 0.03
M_COXA = 0.03
LEG_OUT, LEG_DOWN = 0.05, 0.07
M_LEG = 0.06
FOOT_R, FOOT_T = 0.02, 0.005
FOOT_SEGMENTS, FOOT_RINGS = 32, 8
EFFORT_N_M = 2.0
VELOCITY_RAD_S = 20.0
# The gait (rad, s): the yaw's swing amplitude (each way), the lift in swing, the period, when
# the gait starts (the robot settles into the sand before), how long the table runs.
YAW_AMP = 0.35
LIFT = 0.5
PERIOD_S = 1.0
START_S = 0.5
TABLE_S = 20.0
ROWS_PER_CYCLE = 40
# The legs stand still (every target 0) until START_S - RAMP_S, then go to the gait's first
# targets by START_S.
RAMP_S = 0.1


def foot_mesh() -> tuple[list, list]:
    """A closed disk of radius FOOT_R and thickness FOOT_T centred on the origin, axis z: each
    face FOOT_RINGS rings of FOOT_SEGMENTS, the side one band. Facets: 2 n (2 k - 1) + 2 n."""
    n, k = FOOT_SEGMENTS, FOOT_RINGS
    verts, faces = [], []

    def face(z: float, up: bool) -> list:
        centre = len(verts)
        verts.append((0.0, 0.0, z))
        rings = []
        for r in range(1, k + 1):
            rad = FOOT_R * r / k
            start = len(verts)
            for i in range(n):
                a = 2.0 * math.pi * i / n
                verts.append((rad * math.cos(a), rad * math.sin(a), z))
            rings.append(start)
        def tri(a, b, c):
            faces.append((a, b, c) if up else (a, c, b))
        for i in range(n):
            tri(centre, rings[0] + i, rings[0] + (i + 1) % n)
        for r in range(k - 1):
            inner, outer = rings[r], rings[r + 1]
            for i in range(n):
                j = (i + 1) % n
                tri(inner + i, outer + i, outer + j)
                tri(inner + i, outer + j, inner + j)
        return rings[-1]

    top = face(FOOT_T / 2, True)
    bottom = face(-FOOT_T / 2, False)
    for i in range(n):
        j = (i + 1) % n
        faces.append((bottom + i, bottom + j, top + j))
        faces.append((bottom + i, top + j, top + i))
    return verts, faces


def obj_text(verts: list, faces: list) -> str:
    lines = ["# Written by tools/make_robots.py: the hexapod's flat foot (a closed disk)."]
    lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in verts]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    return "\n".join(lines) + "\n"


def legs() -> list:
    """(name, hip x, side): side +1 left (+y), -1 right."""
    out = []
    for side, s in (("l", 1.0), ("r", -1.0)):
        for pos, x in zip("fmb", HIP_X):
            out.append((f"{side}{pos}", x, s))
    return out


def box_inertia(m: float, a: float, b: float, c: float) -> tuple:
    return (m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0)


def hexapod() -> str:
    ixx, iyy, izz = box_inertia(M_BODY, *BODY)
    parts = [f"""<?xml version="1.0"?>
<!-- Written by tools/make_robots.py: a 12-DOF hexapod with flat disk feet. -->
<robot name="hexapod">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="{M_BODY!r}"/>
      <inertia ixx="{ixx!r}" ixy="0" ixz="0" iyy="{iyy!r}" iyz="0" izz="{izz!r}"/>
    </inertial>
    <visual><geometry><box size="{BODY[0]!r} {BODY[1]!r} {BODY[2]!r}"/></geometry></visual>
  </link>"""]
    # The coxa and the leg as thin rods (their inertias about their own centres); the foot's
    # mass is the leg's.
    c = box_inertia(M_COXA, 0.01, COXA, 0.01)
    leg_len = math.hypot(LEG_OUT, LEG_DOWN)
    i_rod = M_LEG * leg_len * leg_len / 12.0
    for name, x, s in legs():
        yaw_axis = "0 0 -1" if s > 0 else "0 0 1"
        lift_axis = "1 0 0" if s > 0 else "-1 0 0"
        hip_y = s * HIP_Y
        parts.append(f"""  <link name="{name}_coxa">
    <inertial>
      <origin xyz="0 {s * COXA / 2!r} 0" rpy="0 0 0"/>
      <mass value="{M_COXA!r}"/>
      <inertia ixx="{c[1]!r}" ixy="0" ixz="0" iyy="{c[0]!r}" iyz="0" izz="{c[2]!r}"/>
    </inertial>
  </link>
  <link name="{name}_leg">
    <inertial>
      <origin xyz="0 {s * LEG_OUT / 2!r} {-LEG_DOWN / 2!r}" rpy="0 0 0"/>
      <mass value="{M_LEG!r}"/>
      <inertia ixx="{i_rod!r}" ixy="0" ixz="0" iyy="{i_rod!r}" iyz="0" izz="{i_rod!r}"/>
    </inertial>
    <collision>
      <origin xyz="0 {s * LEG_OUT!r} {-LEG_DOWN!r}" rpy="0 0 0"/>
      <geometry><mesh filename="foot.obj"/></geometry>
    </collision>
  </link>
  <joint name="{name}_yaw" type="revolute">
    <parent link="base"/>
    <child link="{name}_coxa"/>
    <origin xyz="{x!r} {hip_y!r} 0" rpy="0 0 0"/>
    <axis xyz="{yaw_axis}"/>
    <limit lower="-0.8" upper="0.8" effort="{EFFORT_N_M!r}" velocity="{VELOCITY_RAD_S!r}"/>
  </joint>
  <joint name="{name}_lift" type="revolute">
    <parent link="{name}_coxa"/>
    <child link="{name}_leg"/>
    <origin xyz="0 {s * COXA!r} 0" rpy="0 0 0"/>
    <axis xyz="{lift_axis}"/>
    <limit lower="-0.5" upper="1.0" effort="{EFFORT_N_M!r}" velocity="{VELOCITY_RAD_S!r}"/>
  </joint>""")
    parts.append("</robot>\n")
    return "\n".join(parts)


def gait_at(t: float, phase0: float) -> tuple[float, float]:
    """One leg's (yaw, lift) targets at time t; phase0: the leg's phase at START_S. Stance (phase
    in [0, 1/2)): the yaw from +YAW_AMP to -YAW_AMP at constant rate, the foot on the ground;
    swing ([1/2, 1)): the yaw back (a half cosine), the lift a half sine of height LIFT."""
    if t < START_S:
        return 0.0, 0.0
    ph = (phase0 + (t - START_S) / PERIOD_S) % 1.0
    if ph < 0.5:
        return YAW_AMP * (1.0 - 4.0 * ph), 0.0
    u = (ph - 0.5) / 0.5
    return -YAW_AMP * math.cos(math.pi * u), LIFT * math.sin(math.pi * u)


def hexapod_gait() -> dict:
    """The alternating tripod: tripod a (lf, rm, lb) starts mid-stance, tripod b (rf, lm, rb) half
    a cycle later, mid-swing (the legs standing still before START_S - RAMP_S). One table per tripod and joint (t_s, target rad), from 0 to
    TABLE_S, ROWS_PER_CYCLE rows a cycle (linear in between)."""
    out = {}
    for tripod, phase0 in (("a", 0.25), ("b", 0.75)):
        for j, col in (("yaw", 0), ("lift", 1)):
            rows = ["t_s,target_rad"]
            n = int(round((TABLE_S - START_S) / PERIOD_S * ROWS_PER_CYCLE))
            times = [0.0, START_S - RAMP_S] + [START_S + i * PERIOD_S / ROWS_PER_CYCLE for i in range(n + 1)]
            for t in times:
                rows.append(f"{t!r},{gait_at(t, phase0)[col]!r}")
            out[f"hexapod_{tripod}_{j}.csv"] = (
                f"# Written by tools/make_robots.py: the hexapod's tripod {tripod} ({j}), rad.\n"
                + "\n".join(rows) + "\n"
            )
    return out


def main() -> None:
    for name, text in [("cube_hopper", cube_hopper()), ("paper_hopper", paper_hopper())]:
        out = ROOT / "scenes" / "robots" / name / f"{name}.urdf"
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text)
        print(f"wrote {out.relative_to(ROOT)}")
    hexdir = ROOT / "scenes" / "robots" / "hexapod"
    hexdir.mkdir(parents=True, exist_ok=True)
    (hexdir / "hexapod.urdf").write_text(hexapod())
    verts, faces = foot_mesh()
    (hexdir / "foot.obj").write_text(obj_text(verts, faces))
    print(f"wrote {(hexdir / 'hexapod.urdf').relative_to(ROOT)}, foot.obj ({len(faces)} facets)")
    for name, text in hexapod_gait().items():
        p = ROOT / "scenes" / "drives" / name
        p.write_text(text)
        print(f"wrote {p.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
