# SPDX-License-Identifier: MIT
"""A private Virtuoso on loopback for the fleet test and benchmark: its own ini and database
folder under a work directory, started with virtuoso-t +foreground, killed (SIGKILL, as an
outage) and started again on the same database, shut down through isql-vt at the end.

    v = Virtuoso("/tmp/rkg-fleet-virt", sql_port=21131, http_port=28910)
    v.start()            # returns once /sparql answers; anonymous SPARQL may update
    v.kill(); v.start()  # an outage: the database folder stays
    v.stop()             # isql shutdown, then the folder is removed
"""
import os
import shutil
import signal
import socket
import subprocess
import time
import urllib.parse
import urllib.request

VIRTUOSO = shutil.which("virtuoso-t") or "/usr/bin/virtuoso-t"
ISQL = shutil.which("isql-vt") or "/usr/bin/isql-vt"

# Small buffers (8 KiB pages: 20000 = ~160 MB): the test's data is a few hundred thousand quads.
INI = """[Database]
DatabaseFile = {w}/db/virtuoso.db
ErrorLogFile = {w}/db/virtuoso.log
LockFile = {w}/db/virtuoso.lck
TransactionFile = {w}/db/virtuoso.trx
xa_persistent_file = {w}/db/virtuoso.pxa
ErrorLogLevel = 7
FileExtend = 200
MaxCheckpointRemap = 2000
Striping = 0
TempStorage = TempDatabase

[TempDatabase]
DatabaseFile = {w}/db/virtuoso-temp.db
TransactionFile = {w}/db/virtuoso-temp.trx
MaxCheckpointRemap = 2000
Striping = 0

[Parameters]
ServerPort = 127.0.0.1:{sql_port}
LiteMode = 0
DisableUnixSocket = 1
DisableTcpSocket = 0
MaxClientConnections = 20
CheckpointInterval = 60
O_DIRECT = 0
CaseMode = 2
MaxStaticCursorRows = 5000
CheckpointAuditTrail = 0
AllowOSCalls = 0
SchedulerInterval = 10
DirsAllowed = ., {w}
ThreadCleanupInterval = 0
ThreadThreshold = 10
ResourcesCleanupInterval = 0
FreeTextBatchSize = 100000
SingleCPU = 0
PrefixResultNames = 0
RdfFreeTextRulesSize = 100
IndexTreeMaps = 64
MaxMemPoolSize = 200000000
MaxQueryMem = 1G
VectorSize = 1000
MaxVectorSize = 1000000
AdjustVectorSize = 0
ThreadsPerQuery = 2
AsyncQueueMaxThreads = 10
NumberOfBuffers = {buffers}
MaxDirtyBuffers = {dirty}

[HTTPServer]
ServerPort = 127.0.0.1:{http_port}
ServerRoot = {w}/vsp
MaxClientConnections = 16
DavRoot = DAV
EnabledDavVSP = 0
HTTPProxyEnabled = 0
TempASPXDir = 0
ServerThreads = 16
MaxKeepAlives = 16
KeepAliveTimeout = 10
HTTPThreadSize = 280000
HttpPrintWarningsInOutput = 0
Charset = UTF-8
EnabledGzipContent = 0

[Client]
SQL_PREFETCH_ROWS = 100
SQL_PREFETCH_BYTES = 16000
SQL_QUERY_TIMEOUT = 0
SQL_TXN_TIMEOUT = 0

[SPARQL]
ResultSetMaxRows = 100000000
MaxQueryCostEstimationTime = 3000
MaxQueryExecutionTime = 600
DefaultQuery = select distinct ?Concept where {{[] a ?Concept}} LIMIT 100
DeferInferenceRulesInit = 0
"""


def port_free(port):
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        s.bind(("127.0.0.1", port))
        return True
    except OSError:
        return False
    finally:
        s.close()


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def available():
    return os.access(VIRTUOSO, os.X_OK) and os.access(ISQL, os.X_OK)


class Virtuoso:
    def __init__(self, work, sql_port=None, http_port=None, buffers=20000):
        self.work = work
        self.sql_port = sql_port or free_port()
        self.http_port = http_port or free_port()
        self.buffers = buffers
        self.proc = None
        self.log = None
        self.url = "http://127.0.0.1:%d/sparql" % self.http_port
        self.granted = False

    def isql(self, sql, timeout=600):
        p = subprocess.run([ISQL, "127.0.0.1:%d" % self.sql_port, "dba", "dba", "VERBOSE=OFF",
                            "BANNER=OFF", "PROMPT=OFF", "ECHO=OFF", "ERRORS=STDOUT"],
                           input=sql, text=True, capture_output=True, timeout=timeout)
        out = p.stdout + p.stderr
        if "*** Error" in out or p.returncode != 0:
            raise RuntimeError("isql failed (rc %d): %s" % (p.returncode, out[-1500:]))
        return out

    def start(self, timeout=180):
        if self.proc is None and not os.path.isdir(os.path.join(self.work, "db")):
            shutil.rmtree(self.work, ignore_errors=True)
            for d in ("db", "vsp"):
                os.makedirs(os.path.join(self.work, d))
            with open(os.path.join(self.work, "virtuoso.ini"), "w") as f:
                f.write(INI.format(w=self.work, sql_port=self.sql_port, http_port=self.http_port,
                                   buffers=self.buffers, dirty=self.buffers * 3 // 4))
        for p in (self.sql_port, self.http_port):
            if not port_free(p):
                raise RuntimeError("port %d on 127.0.0.1 is busy" % p)
        self.log = open(os.path.join(self.work, "stdout.txt"), "a")
        self.proc = subprocess.Popen([VIRTUOSO, "+foreground", "+configfile",
                                      os.path.join(self.work, "virtuoso.ini")],
                                     cwd=os.path.join(self.work, "db"), stdout=self.log,
                                     stderr=subprocess.STDOUT)
        t0 = time.time()
        while True:
            if self.proc.poll() is not None:
                raise RuntimeError("virtuoso-t exited early; see %s/db/virtuoso.log" % self.work)
            try:
                urllib.request.urlopen(self.url + "?query=ASK%7B%7D", timeout=2).read()
                break
            except Exception:  # noqa: BLE001
                if time.time() - t0 > timeout:
                    raise RuntimeError("virtuoso did not come up in %d s" % timeout)
                time.sleep(0.3)
        if not self.granted:
            self.isql('GRANT SPARQL_UPDATE TO "SPARQL";\n')
            self.granted = True
        return time.time() - t0

    def kill(self):
        """SIGKILL: an outage without a clean shutdown (Virtuoso replays its log on restart)."""
        if self.proc is not None:
            self.proc.send_signal(signal.SIGKILL)
            self.proc.wait()
            self.proc = None
        # the listening sockets go with the process; wait until the ports are free again
        t0 = time.time()
        while not (port_free(self.sql_port) and port_free(self.http_port)) and time.time() - t0 < 30:
            time.sleep(0.2)

    def stop(self, remove=True):
        if self.proc is not None:
            try:
                self.isql("shutdown;\n", timeout=120)
            except Exception:  # noqa: BLE001  (isql loses the connection during shutdown)
                pass
            try:
                self.proc.wait(timeout=120)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
            self.proc = None
        if self.log:
            self.log.close()
            self.log = None
        if remove:
            shutil.rmtree(self.work, ignore_errors=True)

    def query(self, sparql, accept="text/tab-separated-values", timeout=120):
        body = urllib.parse.urlencode({"query": sparql}).encode()
        req = urllib.request.Request(self.url, data=body, headers={
            "Content-Type": "application/x-www-form-urlencoded", "Accept": accept})
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.read().decode("utf-8")

    def update(self, sparql, timeout=120):
        req = urllib.request.Request(self.url, data=sparql.encode(), headers={
            "Content-Type": "application/sparql-update"})
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status
