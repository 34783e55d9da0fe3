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


def box_inertia(m: float, x: float, y: float, z: float) -> str:
    ixx, iyy, izz = (m * (y * y + z * z) / 12.0, m * (x * x + z * z) / 12.0,
                     m * (x * x + y * y) / 12.0)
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
      {box_inertia(m_step, h0, w, b)}
    </inertial>
    <visual><geometry><box size="{h0!r} {w!r} {b!r}"/></geometry></visual>
    <collision><geometry><box size="{h0!r} {w!r} {b!r}"/></geometry></collision>
  </link>
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="{m_body!r}"/>
      {box_inertia(m_body, bx, by, bz)}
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


def main() -> None:
    for name, text in [("cube_hopper", cube_hopper()), ("paper_hopper", paper_hopper())]:
        out = ROOT / "scenes" / "robots" / name / f"{name}.urdf"
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text)
        print(f"wrote {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
