"""Runs an exported ROS 2 program with a fake clock: time.monotonic() is
the sum of the time.sleep()s so far, and each sleep prints "sleep S". With
STOP_AFTER_SLEEPS=N the N-th sleep raises KeyboardInterrupt, as Ctrl-C
would. usage: python3 fake_clock.py PLAN.py [ARGS...]"""
import os
import runpy
import sys
import time

now = [0.0]
count = [0]
stop_after = int(os.environ.get('STOP_AFTER_SLEEPS', '0'))


def sleep(s):
    count[0] += 1
    if stop_after and count[0] == stop_after:
        raise KeyboardInterrupt
    print('sleep %r' % s, flush=True)
    now[0] += s


time.sleep = sleep
time.monotonic = lambda: now[0]
sys.argv = sys.argv[1:]
runpy.run_path(sys.argv[0], run_name='__main__')
