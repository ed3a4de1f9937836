# ms_widgets: panels and the main window.
