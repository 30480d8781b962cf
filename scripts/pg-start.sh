#!/usr/bin/env bash
# Start a throw-away PostgreSQL server for the database tests and print its SQLAlchemy URL.
# Installs Debian's postgresql package when it is missing (needs root).  Used by .ci/run; handy locally:
#   export MOTORSEL_TEST_PG_URL=$(scripts/pg-start.sh)
set -euo pipefail
PORT="${MOTORSEL_PG_PORT:-54329}"
DATA="${MOTORSEL_PG_DATA:-/tmp/motorsel-pg-$PORT}"
bindir=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1 || true)
if [ -z "$bindir" ] || [ ! -x "$bindir/initdb" ]; then
  echo "installing PostgreSQL (apt-get)..." >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >&2
  apt-get install -y -qq postgresql >&2
  bindir=$(ls -d /usr/lib/postgresql/*/bin | sort -V | tail -n 1)
fi
run_as_pg() {
  if [ "$(id -u)" = "0" ]; then su postgres -s /bin/bash -c "$*"; else bash -c "$*"; fi
}
if ! run_as_pg "'$bindir/pg_isready' -q -h /tmp -p $PORT" 2>/dev/null; then
  if [ ! -f "$DATA/PG_VERSION" ]; then
    mkdir -p "$DATA"
    [ "$(id -u)" = "0" ] && chown postgres:postgres "$DATA"
    run_as_pg "'$bindir/initdb' -D '$DATA' -A trust -U postgres >/dev/null"
  fi
  run_as_pg "'$bindir/pg_ctl' -D '$DATA' -l '$DATA/server.log' -o '-p $PORT -k /tmp -c listen_addresses=127.0.0.1' -w start >/dev/null"
fi
run_as_pg "'$bindir/psql' -h /tmp -p $PORT -U postgres -tAc \"SELECT 1 FROM pg_database WHERE datname='motorsel_test'\" | grep -q 1 || '$bindir/createdb' -h /tmp -p $PORT -U postgres motorsel_test"
echo "postgresql+psycopg://postgres@127.0.0.1:$PORT/motorsel_test"
