#!/usr/bin/env python3
"""Runs a command in a private Xvfb: with_xvfb.py [--screen WxHxD] -- COMMAND ARGS...

CI's editor_e2e failed twice with "X11: Failed to open display" although an Xvfb was running.
An X server resets when its last client disconnects and refuses connections while it does: a
test's next client (the editor started again, or the first one after an earlier X call) lost
that race about once in fifty tries here, so the server runs with -noreset. And Xvfb chooses a
free display number itself (-displayfd), where xvfb-run -a guesses from /tmp/.X*-lock files,
which a server in another sandbox on a shared host does not leave in our /tmp.
Exits with the command's status; 1 with a message naming Xvfb if the server does not start.
Python standard library only.
"""
import argparse
import os
import select
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time

START_TIMEOUT_S = 30.0
START_ATTEMPTS = 3


def start_xvfb(screen, log):
    """Starts Xvfb; returns (process, display number). Raises RuntimeError if it does not start."""
    read_end, write_end = os.pipe()
    server = subprocess.Popen(
        # -noreset: see the module's comment (without it, 4 of 200 back-to-back probes failed).
        ["Xvfb", "-displayfd", str(write_end), "-screen", "0", screen, "-nolisten", "tcp", "-noreset"],
        pass_fds=(write_end,), stdout=log, stderr=log)
    os.close(write_end)
    reported = b""
    deadline = time.monotonic() + START_TIMEOUT_S
    try:
        while not reported.endswith(b"\n"):
            left = deadline - time.monotonic()
            if left <= 0:
                raise RuntimeError(f"Xvfb did not report a display within {START_TIMEOUT_S:.0f} s")
            ready, _, _ = select.select([read_end], [], [], left)
            if not ready:
                continue
            chunk = os.read(read_end, 32)
            if not chunk:  # Xvfb closed the pipe without a number: it exited
                raise RuntimeError(f"Xvfb exited (code {server.wait()}) before it accepted connections")
            reported += chunk
    except BaseException:
        stop_xvfb(server)
        raise
    finally:
        os.close(read_end)
    return server, int(reported.strip())


def accepts_clients(display):
    """True if the server at :display completes an X11 connection setup without a cookie.

    Xvfb reports its number when its sockets listen, and a server that then fails to start (or
    another one answering on the socket) would leave the command without a display. Tries the
    abstract socket first, as libxcb does, then the socket file."""
    request = struct.pack("<cxHHHHxx", b"l", 11, 0, 0, 0)
    for address in (f"\0/tmp/.X11-unix/X{display}", f"/tmp/.X11-unix/X{display}"):
        try:
            with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as connection:
                connection.settimeout(5.0)
                connection.connect(address)
                connection.sendall(request)
                return connection.recv(1) == b"\x01"  # 0 failed, 1 success, 2 authenticate
        except OSError:
            continue
    return False


def stop_xvfb(server):
    if server.poll() is None:
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()


def main():
    parser = argparse.ArgumentParser(usage="with_xvfb.py [--screen WxHxD] -- COMMAND [ARGS...]")
    parser.add_argument("--screen", default="1600x1000x24", help="Xvfb screen 0 geometry (WxHxD)")
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("no command given after --")
    if shutil.which("Xvfb") is None:
        print("with_xvfb.py: Xvfb is not installed (Debian package xvfb)", file=sys.stderr)
        return 1
    # SIGTERM (from anything but CTest, whose timeout kills the whole tree) ends the command's
    # process group and the server through the finally clauses below.
    def terminate(*_):
        raise SystemExit(143)
    signal.signal(signal.SIGTERM, terminate)
    with tempfile.TemporaryFile(mode="w+") as log:
        server = None
        try:
            for attempt in range(1, START_ATTEMPTS + 1):
                try:
                    server, display = start_xvfb(args.screen, log)
                except RuntimeError as e:
                    problem = str(e)
                else:
                    if accepts_clients(display):
                        break
                    problem = f"Xvfb reported display :{display}, which then refused a connection"
                    stop_xvfb(server)
                    server = None
                print(f"with_xvfb.py: attempt {attempt} of {START_ATTEMPTS}: {problem}", file=sys.stderr)
            if server is None:
                log.seek(0)
                print(f"with_xvfb.py: no X server; Xvfb's output:\n{log.read()}", file=sys.stderr)
                return 1
            env = dict(os.environ, DISPLAY=f":{display}")
            env.pop("XAUTHORITY", None)  # the private server has no cookie: local clients connect
            env.pop("WAYLAND_DISPLAY", None)  # a Wayland-first GLFW would leave the Xvfb unused
            try:
                # Its own process group, so that the editor a test script starts goes with it.
                child = subprocess.Popen(command, env=env, start_new_session=True)
            except OSError as e:
                print(f"with_xvfb.py: cannot run {command[0]}: {e}", file=sys.stderr)
                return 127
            try:
                status = child.wait()
            finally:
                if child.poll() is None:
                    os.killpg(child.pid, signal.SIGKILL)
                    child.wait()
            if status != 0:
                log.seek(0)
                output = log.read().strip()
                if output:
                    print(f"with_xvfb.py: the command failed; Xvfb's output:\n{output}", file=sys.stderr)
        finally:
            if server is not None:
                stop_xvfb(server)
    return status if status >= 0 else 128 - status

if __name__ == "__main__":
    sys.exit(main())
