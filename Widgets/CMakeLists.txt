# Widgets (Qt-free VTK widgets: dilation slider, mode switches, object and subtree toggles,
# picking) arrive with the render delegate; see Widgets/README.md. Nothing is built here yet.
