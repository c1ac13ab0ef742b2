"""Prints the folder Debian's python3 reads installed packages from, for an install prefix.

Used by `cmake --install` (python/CMakeLists.txt): /usr/local -> /usr/local/lib/python3.X/
dist-packages and /usr -> /usr/lib/python3/dist-packages on Debian (its posix_local and
deb_system schemes); any other prefix, or a Python without those schemes, gets the standard
PREFIX/lib/python3.X/site-packages.
"""
import os
import sys
import sysconfig

prefix = os.path.normpath(sys.argv[1])
schemes = sysconfig.get_scheme_names()
if prefix == "/usr/local" and "posix_local" in schemes:
    # Debian's posix_local puts "local/" after the base
    path = sysconfig.get_path("platlib", "posix_local", vars={"base": "/usr", "platbase": "/usr"})
elif prefix == "/usr" and "deb_system" in schemes:
    path = sysconfig.get_path("platlib", "deb_system", vars={"base": "/usr", "platbase": "/usr"})
else:
    path = sysconfig.get_path("platlib", "posix_prefix", vars={"base": prefix, "platbase": prefix})
print(path)
