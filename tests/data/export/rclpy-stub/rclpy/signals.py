"""rclpy.signals of the stand-in: the option that keeps rclpy's handler out."""


class SignalHandlerOptions:
    NO = 'NO'
