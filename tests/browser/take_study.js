#!/usr/bin/env node
/*
 * Takes one session of an olhar study as a participant would: opens the
 * session page from file:// in headless Chromium (offline), starts, and on
 * every scene plays each animation and answers every question by clicking
 * (and typing, for free text), reloads the page part-way to check that
 * nothing is lost, goes on to the end and saves the answers file with the
 * page's own button. Driven by tests/test_study_browser.c, which imports
 * the file and checks the report's figures.
 *
 * Usage:
 *   node take_study.js --page SESSION.html --save FILE.json --session N
 *        [--hidden WORD,WORD] [--shown 'TEXT|TEXT']
 *
 * The answers are a function of where they are asked, so that the test can
 * compute what the report must say: a rating of the animation under label
 * L (0 for A; 0 for a rating of the scene) in trial t (1-based) of session
 * s on a scale of p points is 1 + (3 t + 2 L + s) mod p; a choice is the label t mod 2 (A or B), but
 * "none" in trial 3 when the question offers it; a rating of the session
 * is 1 + s mod p; a text is "answer to QUESTION".
 * --hidden names words the page must not show (the conditions' names, or
 * English words on a page in another language); --shown names texts the
 * pages must show somewhere, from the welcome to the save button (the
 * fixed texts of the page's language).
 *
 * Prints "CHECK name pass|fail detail" lines, then "DONE"; exits 0 when
 * the checks ran, 2 on a usage error, 3 when the browser could not be
 * driven.
 */
'use strict';

const fs = require('fs');
const os = require('os');
const path = require('path');
const { chromium } = require('playwright-core');

const CHROMIUM = process.env.OLHAR_CHROMIUM || '/usr/bin/chromium';
const FLAGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic',
  '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync',
];

function parseArguments(argv) {
  const options = { hidden: [], shown: [] };
  for (let i = 0; i < argv.length; i += 2) {
    const name = argv[i];
    const value = argv[i + 1];
    if (value === undefined) throw new Error(`${name} needs a value`);
    if (name === '--page') options.page = path.resolve(value);
    else if (name === '--save') options.save = path.resolve(value);
    else if (name === '--session') options.session = Number(value);
    else if (name === '--hidden') options.hidden = value.split(',').filter(Boolean);
    else if (name === '--shown') options.shown = value.split('|').filter(Boolean);
    else throw new Error(`unknown option ${name}`);
  }
  if (!options.page || !options.save || !options.session)
    throw new Error('--page, --save and --session are required');
  return options;
}

function check(name, pass, detail) {
  process.stdout.write(`CHECK ${name} ${pass ? 'pass' : 'fail'} ${String(detail).replace(/\s+/g, ' ')}\n`);
}

/* Answers every question of the step on screen by clicking. */
async function answerStep(page, session) {
  const questions = await page.evaluate(() => {
    const S = window.OLHAR_STUDY;
    return Array.from(document.querySelectorAll('fieldset.question')).map((box) => {
      const key = box.getAttribute('data-key');
      const [trial, id, label] = key.split('|');
      const question = S.questions.find((q) => q.id === id);
      return { key, trial: Number(trial), id, label, kind: question.kind,
               points: question.points, none: question.none !== null };
    });
  });
  for (const question of questions) {
    const box = page.locator(`fieldset.question[data-key="${question.key}"]`);
    if (question.kind === 'text') {
      await box.locator('textarea').fill(`answer to ${question.id}`);
      continue;
    }
    let value;
    if (question.kind === 'likert') {
      if (question.trial > 0) {
        const position = question.label ? question.label.charCodeAt(0) - 65 : 0;
        value = 1 + ((3 * question.trial + 2 * position + session) % question.points);
      } else {
        value = 1 + (session % question.points);
      }
    } else {
      value = question.trial === 3 && question.none ? 'none' : (question.trial % 2 ? 'B' : 'A');
    }
    await box.locator(`input[value="${value}"]`).locator('xpath=..').click();
  }
  return questions.length;
}

async function main() {
  let options;
  try {
    options = parseArguments(process.argv.slice(2));
  } catch (error) {
    process.stderr.write(`take_study: ${error.message}\n`);
    process.exit(2);
  }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'olhar-chromium-'));
  let context = null;
  const watchdog = setTimeout(() => {
    process.stderr.write('take_study: gave up after 150 s\n');
    process.exit(3);
  }, 150000);
  try {
    context = await chromium.launchPersistentContext(profile, {
      executablePath: CHROMIUM, headless: true, args: FLAGS, offline: true,
      acceptDownloads: true, viewport: { width: 700, height: 900 },
    });
    const page = context.pages()[0] || await context.newPage();
    const problems = [];
    const requests = [];
    const pageUrl = 'file://' + options.page;
    page.on('console', (message) => {
      if (message.type() === 'error' || message.type() === 'warning')
        problems.push(`console ${message.type()}: ${message.text()}`);
    });
    page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
    page.on('request', (request) => {
      const url = request.url();
      if (url.split('#')[0] !== pageUrl && !url.startsWith('blob:')) requests.push(url);
    });
    await page.goto(pageUrl, { waitUntil: 'load' });
    const trials = await page.evaluate(() => window.OLHAR_STUDY.trials.length);
    const labels = await page.evaluate(() => window.OLHAR_STUDY.trials[0].labels);
    /* Everything the pages showed, for --shown. */
    let seen = await page.evaluate(() => document.body.innerText);
    await page.click('#next');
    let asked = 0, played = 0, hiddenShown = [];
    for (let step = 1; step <= trials; step++) {
      for (const label of labels) {
        await page.click(`#show-${label}`);
        const frames = await page.evaluate(() => window.olharStudyPlayer.frameCount);
        await page.click('#play');
        await page.waitForTimeout(150);
        const moved = await page.evaluate(() => window.olharStudyPlayer.frame());
        await page.click('#play');
        if (frames > 0 && moved > 0) played++;
      }
      const text = await page.evaluate(() => document.body.innerText);
      seen += '\n' + text;
      for (const word of options.hidden)
        if (new RegExp(`\\b${word}\\b`, 'i').test(text)) hiddenShown.push(`${word} (scene ${step})`);
      asked += await answerStep(page, options.session);
      if (step === 2) {
        /* A reload must keep the answers and the step. */
        const before = await page.evaluate(() => ({
          heading: document.querySelector('h2').textContent,
          checked: document.querySelectorAll('input:checked').length,
        }));
        await page.reload({ waitUntil: 'load' });
        const kept = await page.evaluate(() => ({
          heading: document.querySelector('h2').textContent,
          checked: document.querySelectorAll('input:checked').length,
        }));
        check('reload-keeps-answers', kept.heading === before.heading && kept.checked === before.checked &&
              kept.checked > 0, `after a reload: "${kept.heading}", ${kept.checked} answers checked`);
      }
      const enabled = await page.evaluate(() => !document.getElementById('next').disabled);
      check(`scene-${step}-complete`, enabled, enabled ? 'next enabled' : 'answers missing');
      await page.click('#next');
    }
    check('animations-played', played === trials * labels.length,
          `${played} of ${trials * labels.length} animations played`);
    check('conditions-hidden', hiddenShown.length === 0,
          hiddenShown.length ? `shown: ${hiddenShown.join(', ')}` : 'no condition named');
    seen += '\n' + await page.evaluate(() => document.body.innerText);
    asked += await answerStep(page, options.session);
    await page.click('#next');
    seen += '\n' + await page.evaluate(() => document.body.innerText);
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#save')]);
    await download.saveAs(options.save);
    check('saved', fs.existsSync(options.save),
          `${download.suggestedFilename()} after ${asked} questions`);
    seen += '\n' + await page.evaluate(() => document.body.innerText);
    const absent = options.shown.filter((text) => !seen.includes(text));
    check('texts-shown', absent.length === 0,
          absent.length ? `not shown: ${absent.join(' | ')}` : `${options.shown.length} texts shown`);
    check('no-console-error', problems.length === 0, problems.length ? problems.join(' | ') : 'none');
    check('no-network-request', requests.length === 0, requests.length ? requests.join(' ') : 'none');
    await context.close();
  } catch (error) {
    process.stderr.write(`take_study: ${error.stack || error}\n`);
    if (context) await context.close().catch(() => {});
    fs.rmSync(profile, { recursive: true, force: true });
    process.exit(3);
  }
  clearTimeout(watchdog);
  fs.rmSync(profile, { recursive: true, force: true });
  process.stdout.write('DONE\n');
}

main();
