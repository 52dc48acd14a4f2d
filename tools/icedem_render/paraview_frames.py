"""Run by pvpython on an X server of its own (virtual_display.py: Debian's
pvpython crashes with --force-offscreen-rendering), never imported by
icedem-render itself:
  DISPLAY=... XAUTHORITY=... pvpython paraview_frames.py JOB.json
JOB.json (written by icedem-render) names the XDMF index (an absolute path:
pvpython aborts on a bare "snapshots.xdmf" opened from inside the run
folder), the colouring, its range, the pile and one entry per frame (time,
pile centre, PNG path). The elements are Point Gaussian spheres of radius
D/2, seen from above like the matplotlib pictures; the pile is a cylinder."""
import json
import sys

from paraview.simple import (Calculator, ColorBy, Cylinder, GetAnimationScene,  # noqa: F401
                             GetColorTransferFunction, GetScalarBar, Render, SaveScreenshot,
                             Show, Text, Transform, UpdatePipeline, Xdmf3ReaderS,
                             CreateView)

job = json.load(open(sys.argv[1]))
width, height = job["size"]
view = CreateView("RenderView")
view.ViewSize = [width, height]
view.OrientationAxesVisibility = 0
try:  # 5.10+: the palette would override the background
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.Background = [1.0, 1.0, 1.0]

reader = Xdmf3ReaderS(FileName=[job["xdmf"]])
source, array = reader, job["array"]
if array == "velocity":
    source = Calculator(Input=reader)
    source.ResultArrayName = "speed"
    source.Function = "mag(velocity)"
    array = "speed"
sheet = Show(source, view)
sheet.SetRepresentationType("Point Gaussian")
sheet.GaussianRadius = 0.5 * job["element_diameter"]
sheet.ShaderPreset = "Sphere"
ColorBy(sheet, ("POINTS", array))
lut = GetColorTransferFunction(array)
lut.ApplyPreset("Inferno (matplotlib)" if job["field"] == "damage" else "Viridis (matplotlib)", True)
lut.RescaleTransferFunction(job["range"][0], job["range"][1])
lut.AutomaticRescaleRangeMode = "Never"
sheet.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
bar.Title = job["label"]
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]

# Cylinder's axis is y: rotated to z, then moved to the pile's place each frame.
pile_src = Cylinder(Radius=0.5 * job["pile_diameter"], Height=job["pile_height"], Resolution=96)
pile = Transform(Input=pile_src)
pile.Transform.Rotate = [90.0, 0.0, 0.0]
pile_view = Show(pile, view)
pile_view.ColorArrayName = ['POINTS', '']  # solid colour (ColorBy(rep, None) fails in ParaView 5.11)
pile_view.DiffuseColor = pile_view.AmbientColor = [0.15, 0.15, 0.15]

title = Text()
title_view = Show(title, view)
title_view.Color = [0.0, 0.0, 0.0]
title_view.WindowLocation = "Upper Center"
title_view.FontSize = 14

x0, x1, y0, y1 = job["box"]
xc, yc = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
view.CameraFocalPoint = [xc, yc, 0.0]
view.CameraPosition = [xc, yc, 10.0 * max(x1 - x0, y1 - y0)]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.CameraParallelProjection = 1
# The parallel scale is half the visible height: fit the box's width and height.
view.CameraParallelScale = 0.55 * max(y1 - y0, (x1 - x0) * height / width)

scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
for frame in job["frames"]:
    scene.AnimationTime = frame["time"]
    view.ViewTime = frame["time"]
    pile.Transform.Translate = [frame["pile"][0], frame["pile"][1], 0.0]
    title.Text = frame["title"]
    Render(view)
    SaveScreenshot(frame["png"], view, ImageResolution=[width, height])
    print("wrote " + frame["png"], flush=True)
