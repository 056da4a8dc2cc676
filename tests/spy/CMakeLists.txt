# Tests of teleop-spy.
