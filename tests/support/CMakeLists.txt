# Helpers shared by test binaries. Not a test folder of its own.
