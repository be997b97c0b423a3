"""A TCP proxy that delays every byte by a fixed time each way, for benchmarks of
brokered calls behind a network's round trip (these machines' kernels have no netem).

    python3 delay_proxy.py LISTEN_PORT TARGET_HOST:TARGET_PORT ONE_WAY_MS

Order and throughput are kept: each direction reads as bytes come and writes each
block once it is ONE_WAY_MS old.
"""

import asyncio
import sys
import time


async def pipe(reader, writer, delay):
    queue = asyncio.Queue()

    async def send():
        while True:
            due, block = await queue.get()
            if block is None:
                break
            wait = due - time.monotonic()
            if wait > 0:
                await asyncio.sleep(wait)
            writer.write(block)
            await writer.drain()
        writer.close()

    sending = asyncio.create_task(send())
    try:
        while True:
            block = await reader.read(65536)
            if not block:
                break
            queue.put_nowait((time.monotonic() + delay, block))
    except ConnectionError:
        pass
    queue.put_nowait((0.0, None))
    try:
        await sending
    except ConnectionError:
        pass


async def main():
    port, target, one_way_ms = int(sys.argv[1]), sys.argv[2], float(sys.argv[3])
    host, target_port = target.rsplit(":", 1)
    delay = one_way_ms / 1000.0

    async def serve(client_reader, client_writer):
        try:
            server_reader, server_writer = await asyncio.open_connection(host, int(target_port))
        except OSError:
            client_writer.close()
            return
        await asyncio.gather(
            pipe(client_reader, server_writer, delay),
            pipe(server_reader, client_writer, delay),
        )

    server = await asyncio.start_server(serve, "127.0.0.1", port)
    async with server:
        await server.serve_forever()


if __name__ == "__main__":
    asyncio.run(main())
