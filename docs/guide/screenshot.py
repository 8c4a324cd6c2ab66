"""The last snapshot of an output folder, fluid coloured by pressure with the structure on top,
saved as a PNG: pvbatch docs/guide/screenshot.py OUTPUT PNG."""
import os
import sys

import paraview.simple as pv

out, png = sys.argv[1], sys.argv[2]
view = pv.CreateRenderView()
view.ViewSize = [800, 500]
for name in ("fluid.xdmf", "structure.xdmf"):
    if not os.path.exists(os.path.join(out, name)):
        continue
    source = pv.OpenDataFile(os.path.join(out, name))
    last = max(source.TimestepValues or [0.0])
    view.ViewTime = last
    source.UpdatePipeline(last)
    shown = pv.Show(source, view)
    if name == "fluid.xdmf":
        pv.ColorBy(shown, ("POINTS", "p"))
        shown.RescaleTransferFunctionToDataRange(False, True)  # the range at the shown time
        shown.SetScalarBarVisibility(view, True)
pv.ResetCamera(view)
pv.SaveScreenshot(png, view)
