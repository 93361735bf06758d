"""Check every internal link of the built site with LinkChecker, the site served over HTTP on localhost.

Over HTTP rather than file:// because LinkChecker, run as root (CI), drops its privileges to `nobody`, who may not
read a checkout under a private folder; the server reads the files as the caller. External links are not
followed (the build is offline). Exit status: LinkChecker's (0: no broken link).

    python docs/_ext/check_links.py docs/_build/html
"""
import functools
import http.server
import os
import subprocess
import sys
import threading


class Handler(http.server.SimpleHTTPRequestHandler):
    """The standard file handler, quiet, and with the `LinkChecker` response header: LinkChecker then takes its
    `maxrequestspersecond` beyond 10 (a local server need not be spared)."""

    def end_headers(self):
        self.send_header("LinkChecker", "local")
        super().end_headers()

    def log_message(self, *args, **kwargs):
        pass


def main(site: str) -> int:
    handler = functools.partial(Handler, directory=os.path.abspath(site))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        url = f"http://127.0.0.1:{server.server_address[1]}/index.html"
        config = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "linkcheckerrc")
        exe = os.path.join(os.path.dirname(sys.executable), "linkchecker")
        return subprocess.call([exe, "--config", config, url])
    finally:
        server.shutdown()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "docs/_build/html"))
