"""How soon Ctrl-C stops a long solve: SIGINT is sent to the main thread half a
second into `informed` on a table it cannot finish (50 objects, density 0.3),
and the time from the signal to the KeyboardInterrupt is printed, per try.

    python python/benches/interrupt.py [TRIES]
"""

import signal
import sys
import threading
import time

import rearrange


def main() -> None:
    tries = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    signal.signal(signal.SIGINT, signal.default_int_handler)
    inst = rearrange.generate(50, 0.3, seed=7)
    main_thread = threading.main_thread().ident
    for k in range(tries):
        sent = []

        def interrupt() -> None:
            sent.append(time.monotonic())
            signal.pthread_kill(main_thread, signal.SIGINT)

        timer = threading.Timer(0.5, interrupt)
        timer.start()
        try:
            rearrange.solve(inst, planner="informed", time_limit=120)
            print(f"try {k}: the solve ended before the signal")
        except KeyboardInterrupt:
            print(f"try {k}: stopped {(time.monotonic() - sent[0]) * 1e3:.1f} ms after SIGINT")
        timer.join()


if __name__ == "__main__":
    main()
