"""One run: the closed-loop Diagram of a scenario, Drake's Simulator driving it, how the run
ended (run_status), the numbers it is judged by (metrics) and the assumptions it broke."""
