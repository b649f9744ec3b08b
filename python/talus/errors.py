"""The one error the reader raises for a file it cannot use."""


class StoreError(Exception):
    """A missing, unreadable or non-Talus file. The message names the file and the fix.

    Command-line scripts catch it, print the message and exit with code 2 (docs/store.md, exit codes).
    """
