# Deadlines: a request's headers within --timeout, its body within
# --request-timeout, however slowly the bytes trickle in.

section "deadlines: --timeout 2 --request-timeout 3"
start_daemon deadlines --timeout 2 --request-timeout 3 || return 0

# trickle PHASE: sends a header (or, after full headers, a body) one byte every
# 0.25 s; prints how many seconds until the daemon closed the connection, or
# "open" if it is still open after 8 s.
trickle() {
    python3 - "$PORT" "$1" <<'PY'
import socket, sys, time
port, phase = int(sys.argv[1]), sys.argv[2]
s = socket.create_connection(("127.0.0.1", port))
t0 = time.time()
if phase == "body":
    s.sendall(b"POST /v1/solve HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
              b"Content-Length: 100000\r\n\r\n")
    drip = b" " * 100000
else:
    drip = b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: " + b"a" * 100000
s.settimeout(0.25)
for i in range(len(drip)):
    if time.time() - t0 > 8:
        print("open")
        sys.exit()
    try:
        s.send(drip[i:i + 1])
        if s.recv(100) == b"":
            break
    except socket.timeout:
        continue
    except OSError:
        break
print("%.0f" % (time.time() - t0))
PY
}
within() { [ "$1" != open ] && [ "$1" -ge "$2" ] && [ "$1" -le "$3" ]; }

t=$(trickle headers)
check "headers sent a byte at a time are cut after --timeout (${t} s)" within "$t" 2 4
t=$(trickle body)
check "a body sent a byte at a time is cut after --request-timeout (${t} s)" within "$t" 3 5
check "... both counted" test "$(metric gaussrx_connections_cut_total)" = 2
# An idle keep-alive connection is closed after --timeout too.
exec 3<> "/dev/tcp/127.0.0.1/$PORT"
printf 'GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n' >&3
sleep 4
# (in a subshell: a write to the closed socket is a SIGPIPE)
( printf 'GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n' >&3 ) 2> /dev/null
answers=$(timeout 2 cat <&3 | grep -c '^HTTP/1.1 200')
exec 3<&-
check "a keep-alive connection idle past --timeout is closed (1 answer of 2)" test "$answers" = 1
post /v1/solve "$FIXTURES/one-fixed.request.json"
check "meanwhile normal requests are served" status_is 200
stop_daemon
check "SIGTERM: gaussrxd exits 0" test "$DSTATUS" = 0
