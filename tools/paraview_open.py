"""Open a damsph run folder in ParaView: the water coloured by speed, the
walls (tank and obstacles) translucent grey, time on the frames' times.

    DAMSPH_RUN=RUN paraview --script=tools/paraview_open.py   # in the ParaView window
    pvpython tools/paraview_open.py RUN                       # a window of its own
    pvpython tools/paraview_open.py RUN --png FILE            # a picture of the last frame

RUN/frames.pvd lists each frame as two blocks, 'fluid' and 'walls'
(docs/case-file.md, Outputs in ParaView); this script shows them as two
pipelines of the one reader.
"""
import os
import sys

from paraview.simple import (ColorBy, ExtractBlock, GetActiveViewOrCreate, GetAnimationScene,
                             GetColorTransferFunction, Interact, PVDReader, Render, SaveScreenshot, Show)

# The GUI passes no arguments to a --script, hence the environment variable.
args = sys.argv[1:]
png = None
if "--png" in args:
    i = args.index("--png")
    png = args[i + 1] if i + 1 < len(args) else sys.exit("--png needs a file name")
    del args[i:i + 2]
gui = not args and "DAMSPH_RUN" in os.environ
run = os.environ["DAMSPH_RUN"] if gui else (args[0] if len(args) == 1 else None)
if run is None:
    sys.exit("usage: pvpython paraview_open.py RUN [--png FILE]  (or DAMSPH_RUN=RUN paraview --script=...)")
pvd = os.path.join(run, "frames.pvd")
if not os.path.isfile(pvd):
    sys.exit(f"{pvd}: no such file (a run with output.frames = false writes none)")

frames = PVDReader(registrationName=os.path.basename(os.path.abspath(run)), FileName=pvd)
view = GetActiveViewOrCreate("RenderView")


def block(name):
    # Block selectors name the blocks by their 'name' in frames.pvd (ParaView 5.10 and later).
    return ExtractBlock(registrationName=name, Input=frames, Selectors=[f"/Root/{name}"])


water = Show(block("fluid"), view)
water.SetRepresentationType("Points")
water.PointSize = 3
ColorBy(water, ("POINTS", "velocity", "Magnitude"))
water.SetScalarBarVisibility(view, True)
GetColorTransferFunction("velocity").ApplyPreset("Viridis (matplotlib)", True)

walls = Show(block("walls"), view)
walls.SetRepresentationType("Points")
walls.PointSize = 2
ColorBy(walls, None)
walls.AmbientColor = walls.DiffuseColor = [0.6, 0.6, 0.6]
walls.Opacity = 0.25

scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
# Seen across the flume (x to the right, z up: the x-z plane of a 2D run),
# from a little above for a 3D one.
view.ResetActiveCameraToPositiveY()
if frames.GetDataInformation().GetBounds()[3] > frames.GetDataInformation().GetBounds()[2]:
    view.GetActiveCamera().Elevation(25)
view.ResetCamera()
if png:
    scene.AnimationTime = frames.TimestepValues[-1] if frames.TimestepValues else 0
    water.RescaleTransferFunctionToDataRange(False, True)
    SaveScreenshot(png, view, ImageResolution=[1600, 900])
    print(f"wrote {png}")
elif gui:
    Render(view)
else:
    Interact(view)
