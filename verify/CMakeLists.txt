# Independent checks of results (frdp verify).
