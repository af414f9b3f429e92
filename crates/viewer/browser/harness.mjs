// What the browser tests of `interlock view` (test.mjs) and `interlock studio` (studio.mjs)
// share: starting the server and reading its URL, and launching Debian's Chromium headless.

import { spawn } from 'node:child_process';
import { chromium } from 'playwright-core';

/// Starts `binary args…` and resolves to the server and the URL it prints on its first line.
export async function startServer(binary, args) {
  const server = spawn(binary, args, { stdio: ['ignore', 'pipe', 'inherit'] });
  // The server must not outlive the test, whatever happens to it.
  process.on('exit', () => server.kill());
  const url = await new Promise((resolve, reject) => {
    let seen = '';
    server.stdout.on('data', (d) => {
      seen += d;
      const m = seen.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) resolve(m[0]);
    });
    server.on('exit', (code) => reject(new Error(`interlock ${args[0]} exited with ${code}: ${seen}`)));
    setTimeout(() => reject(new Error('no URL within 60 s')), 60000);
  });
  return { server, url };
}

/// Chromium (CHROMIUM, or Debian's), headless with software WebGL.
export function launchBrowser() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-quic',
      '--no-first-run', '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
}
