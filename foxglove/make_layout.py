"""Writes handrig-layout.json, the Foxglove layout for a handrig pull recording, with the
official layout classes of Foxglove's Python SDK (`pip install foxglove-sdk`, the version pinned in
.ci/run, which checks that the shipped file is what this script makes):

- a 3D panel "Rig" in the display frame `world`, seen from above (orthographic, +z towards the
  viewer), showing /rig/scene (the fixed geometry) and /rig/scene/contacts;
- a Plot panel of the pull force against the displacement: the rig's load cell
  (/rig/load_cell.force_u_n against .u_mm) beside the static model (/static/curve);
- a Plot panel of the per-phalanx contact forces against the displacement.

Usage: python make_layout.py > handrig-layout.json
"""

import foxglove.layouts as fl

# The rig's phalanx colours (src/record/mod.rs, phalanx_rgb), for the contact-force series: up to
# three phalanges per finger (both paper hands); a two-phalanx recording leaves L3 and R3 empty.
COLOURS = {
    "L1": "#1f77b4", "L2": "#2ca02c", "L3": "#17becf",
    "R1": "#d62728", "R2": "#ff7f0e", "R3": "#e377c2",
}


def rig():
    visible = fl.BaseRendererSceneUpdateTopicSettings(visible=True)
    return fl.ThreeDeePanel(
        title="Rig (display frame world, m)",
        config=fl.ThreeDeeConfig(
            follow_tf="world",
            follow_mode="follow-none",
            camera_state=fl.ThreeDeeCameraState(
                perspective=False,
                distance=0.45,
                phi=0.0,
                theta_offset=0.0,
                target=(0.0, 0.0, 0.0),
                target_offset=(0.0, 0.09, 0.0),
                target_orientation=(0.0, 0.0, 0.0, 1.0),
                fovy=45.0,
                near=0.001,
                far=10.0,
            ),
            topics={"/rig/scene": visible, "/rig/scene/contacts": visible},
        ),
    )


def force_plot():
    u = fl.PlotXAxisPath(value="/rig/load_cell.u_mm", enabled=True)
    return fl.PlotPanel(
        title="Pull force against displacement",
        config=fl.PlotConfig(
            paths=[
                fl.PlotSeries(value="/rig/load_cell.force_u_n", label="rig load cell F (N)",
                              enabled=True, color="#d62728", line_size=2.0),
                fl.PlotSeries(value="/static/curve.force_n", x_value_path="/static/curve.u_mm",
                              label="static model F (N)", enabled=True, color="#1f77b4",
                              line_size=1.0, line_style="dashed"),
            ],
            x_axis_val="custom",
            x_axis_path=u,
            x_axis_label="u (mm)",
            show_legend=True,
        ),
    )


def contacts_plot():
    series = []
    for name in COLOURS:
        # By finger and phalanx number, not by index: the index depends on the hand's phalanges.
        finger, j = name[0], int(name[1:])
        series.append(fl.PlotSeries(
            value=f'/rig/contacts.phalanges[:]{{finger=="{finger}"}}{{phalanx=={j}}}.force_n',
            x_value_path="/rig/contacts.u_mm",
            label=f"{name} contact force (N)", enabled=True, color=COLOURS[name],
            line_style="solid" if name.startswith("L") else "dashed"))
    return fl.PlotPanel(
        title="Contact forces per phalanx against displacement",
        config=fl.PlotConfig(
            paths=series,
            x_axis_val="custom",
            x_axis_path=fl.PlotXAxisPath(value="/rig/contacts.u_mm", enabled=True),
            x_axis_label="u (mm)",
            show_legend=True,
        ),
    )


layout = fl.Layout(
    content=fl.SplitContainer(
        direction="row",
        items=[
            fl.SplitItem(proportion=1.2, content=rig()),
            fl.SplitItem(
                proportion=1.0,
                content=fl.SplitContainer(
                    direction="column",
                    items=[fl.SplitItem(content=force_plot()), fl.SplitItem(content=contacts_plot())],
                ),
            ),
        ],
    )
)

if __name__ == "__main__":
    import json

    print(json.dumps(json.loads(layout.to_json()), indent=2))
