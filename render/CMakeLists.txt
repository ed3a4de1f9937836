# ms_render: VTK scene and the Qt 6 GL widget that hosts it.
