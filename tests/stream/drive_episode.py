"""A separate process that drives `semsafe run --operator stream`: a twist toward a point in front
of the robot, one command per reply, each reply printed as one JSON line (flushed) so that the test
that started it can read them and then kill this process.

usage: drive_episode.py ENDPOINT [COMMANDS]   (COMMANDS: stop sending after that many; default: never)
"""

import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "src", "python"))
from semsafe.stream import StreamClient  # noqa: E402


def main():
    endpoint = sys.argv[1]
    limit = int(sys.argv[2]) if len(sys.argv) > 2 else None
    with StreamClient(endpoint, timeout_s=60, connect_timeout_s=60) as client:
        sent = 0
        while limit is None or sent < limit:
            reply = client.send_twist([0.15, 0.05, -0.05], [0.0, 0.0, 0.2])
            sent += 1
            print(json.dumps(reply), flush=True)


if __name__ == "__main__":
    main()
