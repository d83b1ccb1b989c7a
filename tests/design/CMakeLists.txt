# Design tests (issue 4).
