# fab: LinuxCNC's stand-alone G-code interpreter (rs274) checks our programs;
# python3-ezdxf reads our DXF files back (tests/fab/dxf_check.py).
apt_need linuxcnc-uspace python3-ezdxf
