"""The robot-program tests' shared reading (export_arsdk.sh, export_node.sh):
a plan file as (kind, value) pairs, the calls a stand-in robot library
logged, one a line, taken in order, and a command's calibrated hold time."""


def hold(d, rate, accel):
    """how long a command of d (cm or deg) is held at rate with symmetric
    ramps of accel (0: none): d / rate once d >= rate^2 / accel, else
    sqrt(d / accel) (src/model/calibration.c)"""
    if accel <= 0 or d >= rate * rate / accel:
        return d / rate
    return (d / accel) ** 0.5


def read_plan(path):
    rows = [line.split('#')[0].split() for line in open(path)]
    return [(w[0], float(w[1])) for w in rows if w]


class Calls:
    def __init__(self, path):
        self.calls = [line.split() for line in open(path)]
        self.i = 0  # the next call to take

    def take(self, name):
        """the next call, which must be `name`, as its float arguments"""
        call = self.calls[self.i]
        assert call[0] == name, (self.i, call, name)
        self.i += 1
        return [float(x) for x in call[1:]]

    def rest(self):
        return self.calls[self.i:]
