"""A stand-in for ROS 2's rclpy, for tests/export_ros2.sh: every call the
exported node makes is printed as one line ("publish cmd_vel 0.2 0"), so
the test can check the commands, their order and their timing without
ROS. Only what the exported program uses is here."""
import sys

LOG = sys.stdout


def _say(*words):
    print(' '.join(str(w) for w in words), file=LOG, flush=True)


class _Logger:
    def info(self, msg):
        _say('log', msg)


class _Publisher:
    def __init__(self, topic):
        self.topic = topic

    def publish(self, msg):
        _say('publish', self.topic, '%r' % msg.linear.x, '%r' % msg.angular.z)


class Node:
    def __init__(self, name):
        self.name = name

    def create_publisher(self, msg_type, topic, qos):
        _say('create_publisher', msg_type.__name__, topic, qos)
        return _Publisher(topic)

    def get_logger(self):
        return _Logger()

    def destroy_node(self):
        _say('destroy_node')


def init(args=None, signal_handler_options=None):
    _say('init', list(args or []), signal_handler_options)


def create_node(name):
    _say('create_node', name)
    return Node(name)


def shutdown():
    _say('shutdown')
