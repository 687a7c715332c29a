"""Client of `semsafe run --operator stream`: sends commands over ZeroMQ, protocol v1
(src/stream/PROTOCOL.md), and returns each reply (the certified command, the filter status, the
smallest h per kind) as a dict.

Needs python3-zmq (Debian). Timestamps are time.monotonic(), the CLOCK_MONOTONIC that the
receiver compares them with, so client and episode must run on the same host for the age check
(or the episode's stream.max_age_s set to 0).

    with StreamClient("ipc:///tmp/semsafe-1234.sock") as c:
        reply = c.send_twist([0.05, 0, 0], [0, 0, 0])
        print(reply["status"], reply["u_sent"], reply["h_min"])
"""

import json
import math
import time

import zmq
from zmq.utils.monitor import recv_monitor_message

PROTOCOL_VERSION = 1


class StreamTimeout(TimeoutError):
    """No reply within the client's timeout (the episode ended, or is not running)."""


class StreamClient:
    """One REQ socket: each command waits for its reply before the next is sent."""

    def __init__(self, endpoint, timeout_s=5.0, first_seq=1, connect_timeout_s=None):
        """connect_timeout_s: wait up to that long for the episode to listen (None: do not wait).
        Without it, a command sent before the episode binds waits in the socket and arrives old:
        the episode refuses it as stale."""
        self.endpoint = endpoint
        self.timeout_s = float(timeout_s)
        self.seq = int(first_seq) - 1
        self._context = zmq.Context.instance()
        self._socket = None
        self._connect(connect_timeout_s)

    def _connect(self, wait_s=None):
        if self._socket is not None:
            self._socket.close(linger=0)
        self._socket = self._context.socket(zmq.REQ)
        self._socket.setsockopt(zmq.LINGER, 0)
        monitor = self._socket.get_monitor_socket(zmq.EVENT_CONNECTED) if wait_s is not None else None
        self._socket.connect(self.endpoint)
        if monitor is None:
            return
        try:
            if not monitor.poll(int(math.ceil(float(wait_s) * 1000))):
                raise StreamTimeout("no episode listening at %s within %.3g s" % (self.endpoint, float(wait_s)))
            recv_monitor_message(monitor)
        finally:
            self._socket.disable_monitor()
            monitor.close(linger=0)

    def send_twist(self, linear_m_s, angular_rad_s=(0.0, 0.0, 0.0)):
        """TCP twist in the world frame: linear (m/s) and angular (rad/s), 3 numbers each."""
        twist = [float(v) for v in list(linear_m_s) + list(angular_rad_s)]
        if len(twist) != 6:
            raise ValueError("send_twist: linear and angular must have 3 numbers each")
        return self._request({"twist": twist})

    def send_dq(self, dq_rad_s):
        """Joint velocities (rad/s) of the 7 joints, straight to the filter."""
        dq = [float(v) for v in dq_rad_s]
        if len(dq) != 7:
            raise ValueError("send_dq: 7 joint velocities expected, got %d" % len(dq))
        return self._request({"dq": dq})

    def send_stop(self, reason="client done"):
        """Asks the episode to decelerate to rest (it goes on until a new command)."""
        return self._request({"stop": str(reason)})

    def send_raw(self, text):
        """Sends text as it is (for tests of the receiver's checks); returns the reply dict."""
        return self._exchange(text)

    def _request(self, fields):
        self.seq += 1
        message = {"v": PROTOCOL_VERSION, "seq": self.seq, "t_send_s": time.monotonic()}
        message.update(fields)
        # allow_nan=False: the receiver would refuse NaN anyway; say so here, where it came from.
        try:
            text = json.dumps(message, allow_nan=False)
        except ValueError:
            raise ValueError("command has a non-finite value: %r" % (fields,)) from None
        return self._exchange(text)

    def _exchange(self, text):
        self._socket.send_string(text)
        if not self._socket.poll(int(math.ceil(self.timeout_s * 1000))):
            # A REQ socket that lost its reply cannot send again: start a fresh one.
            self._connect()
            raise StreamTimeout("no reply from %s within %.3g s" % (self.endpoint, self.timeout_s))
        return json.loads(self._socket.recv_string())

    def close(self):
        if self._socket is not None:
            self._socket.close(linger=0)
            self._socket = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
