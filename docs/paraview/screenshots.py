"""ParaView screenshots of the README (a local check, not a CI step):

    xvfb-run -a pvbatch docs/paraview/screenshots.py OUT_DIR

OUT_DIR holds the files of ``python -m compare cases/case1.yaml --out OUT_DIR`` and
``python -m compare cases/assumptions.yaml --out OUT_DIR``; the PNGs go to docs/.
"""
import os
import sys

from paraview.simple import (ColorBy, CreateView, GetColorTransferFunction, GetScalarBar, OpenDataFile, Render,
                             SaveScreenshot, Show, Text, Threshold, WarpByVector)

out = sys.argv[1]
docs = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir)


def shot(vtu, array, association, title, png, scale=1e5, component=None, beams_only=False):
    view = CreateView("RenderView")
    view.ViewSize = [1100, 900]
    view.OrientationAxesVisibility = 1
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    source = OpenDataFile(os.path.join(out, vtu))
    warp = WarpByVector(Input=source)
    warp.Vectors = ["POINTS", "displacement"]
    warp.ScaleFactor = scale
    colored = warp
    if beams_only:  # joints, links and springs in grey; the beams (kind 0) coloured
        rest = Show(warp, view)
        rest.ColorArrayName = ["POINTS", ""]
        rest.AmbientColor = rest.DiffuseColor = [0.35, 0.35, 0.35]
        rest.LineWidth = 2.0
        rest.PointSize = 7.0
        colored = Threshold(Input=warp)
        colored.Scalars = ["CELLS", "kind"]
        try:
            colored.LowerThreshold, colored.UpperThreshold = -0.5, 0.5
        except AttributeError:
            colored.ThresholdRange = [-0.5, 0.5]
    display = Show(colored, view)
    display.LineWidth = 4.0
    display.PointSize = 6.0
    ColorBy(display, (association, array) if component is None else (association, array, component))
    lut = GetColorTransferFunction(array)
    display.RescaleTransferFunctionToDataRange(True, False)
    bar = GetScalarBar(lut, view)
    bar.Title = array if component is None else f"{array} {component}"
    bar.ComponentTitle = ""
    bar.Visibility = 1
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    display.SetScalarBarVisibility(view, True)
    label = Text(Text=f"{title}\nWarp By Vector 'displacement' x {scale:g}")
    text = Show(label, view)
    text.Color = [0, 0, 0]
    text.FontSize = 14
    text.WindowLocation = "Upper Center"
    view.CameraPosition = [5, 0.0, 0.6]
    view.CameraFocalPoint = [0, 0.0, 0.6]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    Render(view)
    SaveScreenshot(os.path.join(docs, png), view, ImageResolution=[1100, 900])


shot("case1.vtu", "N", "CELLS", "Example 1 (bars as printed), FE under W = (500 N, 500 N, 0): axial force N (N)"
     "\nbeams coloured (kind = 0); rigid links, joints and springs grey", "case1_paraview.png", beams_only=True)
shot("assumptions_detailed.vtu", "displacement", "POINTS",
     "Example 1, every assumption relaxed (detailed model): |displacement| (m)", "assumptions_paraview.png",
     component="Magnitude")
