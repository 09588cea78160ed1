"""Hosts on one machine: network namespaces joined by a Linux bridge (issue 17's fault runs).

    lab = Lab("adccf123", ["c", "a", "b"])   # namespaces adccf123-{sw,c,a,b}, 10.231.0.{1,2,3}
    p = lab.popen("a", [adccd, "--interface", lab.address("a"), ...])
    lab.cut("a"); lab.heal("a")              # link down / up on the switch side
    lab.close()                              # deletes every namespace it made (their veths go too)

Nothing is added to the root namespace: each host's veth is created inside the switch namespace
with its peer moved straight into the host's namespace, so the only traffic is between these
namespaces (and each one's loopback). The kernel has no netem qdisc here, so a fault is a cut
link, not delay or loss. Namespaces share /dev/shm with the host, so a daemon started "elsewhere"
finds the scene segments its predecessor wrote. Needs root and iproute2 (`ip`).
"""
import os
import shutil
import subprocess

SUBNET = "10.231.0"


def available():
    """None when namespaces can be made here, else the reason they cannot."""
    if os.geteuid() != 0:
        return "not root (ip netns needs CAP_SYS_ADMIN)"
    if shutil.which("ip") is None:
        return "no `ip` (iproute2) on PATH"
    probe = f"adccprobe{os.getpid()}"
    r = subprocess.run(["ip", "netns", "add", probe], capture_output=True, text=True)
    if r.returncode != 0:
        return "ip netns add failed: " + r.stderr.strip()
    subprocess.run(["ip", "netns", "del", probe], capture_output=True)
    return None


def ip(*args):
    r = subprocess.run(["ip", *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"ip {' '.join(args)}: {r.stderr.strip()}")


class Lab:
    def __init__(self, tag, hosts):
        self.tag, self.hosts, self.made = tag, list(hosts), []
        self.switch = f"{tag}-sw"
        try:
            self._add_ns(self.switch)
            ip("-n", self.switch, "link", "add", "br0", "type", "bridge")  # STP off: ports forward at once
            ip("-n", self.switch, "link", "set", "br0", "up")
            for i, h in enumerate(self.hosts):
                ns = self.ns(h)
                self._add_ns(ns)
                ip("-n", self.switch, "link", "add", self.port(h), "type", "veth", "peer", "name", "eth0", "netns", ns)
                ip("-n", self.switch, "link", "set", self.port(h), "master", "br0", "up")
                ip("-n", ns, "addr", "add", f"{self.address(h)}/24", "dev", "eth0")
                ip("-n", ns, "link", "set", "eth0", "up")
        except Exception:
            self.close()
            raise

    def _add_ns(self, name):
        ip("netns", "add", name)
        self.made.append(name)
        ip("-n", name, "link", "set", "lo", "up")

    def ns(self, host):
        return f"{self.tag}-{host}"

    def port(self, host):
        return f"p-{host}"

    def address(self, host):
        return f"{SUBNET}.{self.hosts.index(host) + 1}"

    def addresses(self, exclude=()):
        return [self.address(h) for h in self.hosts if h not in exclude]

    def popen(self, host, argv, **kw):
        """A process in `host`'s namespace (`ip netns exec` execs it: the pid is the program's)."""
        return subprocess.Popen(["ip", "netns", "exec", self.ns(host), *argv], **kw)

    def cut(self, host):
        ip("-n", self.switch, "link", "set", self.port(host), "down")

    def heal(self, host):
        ip("-n", self.switch, "link", "set", self.port(host), "up")

    def close(self):
        for name in reversed(self.made):
            subprocess.run(["ip", "netns", "del", name], capture_output=True)
        self.made = []
